# measure.width_directions is a count of at least 4.
experiment: dataset
objects: [soda_can]
measure:
  width_directions: -1
