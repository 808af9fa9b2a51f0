# CI: the simulated Kinect and perception on three embedded objects at two cells, with clutter;
# checked against results/baseline/ci-simulate.json.
name: ci-simulate
experiment: simulate
seed: 1
objects: [soda_can, milk_carton, toilet_paper_roll]
locations: [C3, C4]
clutter:
  - {object: household/raisins_box, location: B2}
