# A focal length of .nan.
experiment: simulate
objects: [soda_can]
camera:
  fx: .nan
