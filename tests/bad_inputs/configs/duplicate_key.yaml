# seed twice: YAML parsers keep one silently; symgrasp refuses.
experiment: dataset
objects: [soda_can]
seed: 1
seed: 2
