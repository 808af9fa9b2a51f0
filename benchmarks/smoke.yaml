# Smoke run (seconds): a few embedded objects at two table cells through the simulated Kinect and
# perception. Writes results/smoke/{results.json, simulate.csv, simulate.md, figures/, clouds/}.
name: smoke
experiment: simulate
seed: 1
objects: [soda_can, creamer_bottle, milk_carton, mug_body]
locations: [C3, B4]
clutter:
  - {object: household/raisins_box, location: D2}
