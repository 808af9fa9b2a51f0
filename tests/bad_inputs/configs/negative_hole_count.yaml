# sensor.hole_count is a count >= 0.
experiment: simulate
objects: [soda_can]
sensor:
  hole_count: -3
