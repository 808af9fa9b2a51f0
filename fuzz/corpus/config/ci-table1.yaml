# CI: Table I on three embedded objects at two placements; checked against results/baseline/ci-table1.json.
name: ci-table1
experiment: table1
seed: 1
objects: [apple, raisins_box, creamer_bottle]
locations: [P1, P3]
table1:
  paper: [apple, raisins, creamer]
  inputs: [symmetry, plain]
