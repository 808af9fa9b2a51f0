# An unclosed flow sequence.
experiment: dataset
objects: [soda_can, soup_can
seed: 1
