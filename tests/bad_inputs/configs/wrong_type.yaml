# seed must be an integer.
experiment: dataset
objects: [soda_can]
seed: many
