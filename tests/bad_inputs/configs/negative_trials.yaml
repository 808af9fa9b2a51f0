# trials must be at least 1.
experiment: simulate
objects: [soda_can]
trials: -2
