# CI: Table II on two embedded objects at two locations among clutter, both methods, 5 simulated
# executions per cell; checked against results/baseline/ci-table2.json.
name: ci-table2
experiment: table2
seed: 1
objects: [creamer_bottle, toilet_paper_roll]
locations: [C3, C4]
trials: 1
clutter:
  - {object: household/soup_can, location: B2}
  - {object: household/jam_jar, location: D3}
table2:
  methods: [extrusion, superquadric]
  paper: [creamer, roll]
  executions: 5
