# Objects must start 0.5 m above the table: perception finds none.
experiment: simulate
objects: [soda_can]
locations: [C3]
perception:
  object_min_height: 0.5
outputs:
  figures: false
  clouds: false
