# cut.samples is a count of at least 100.
experiment: simulate
view: cut
objects: [soda_can]
cut:
  samples: -5000
