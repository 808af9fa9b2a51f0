# Success of the Table II grasps against calibration noise: the table2 scenes, each planned once,
# executed 20 times at every noise level (σ multiples of 5 mm and 2°: 0, 1, 2.5, 5, 10 mm).
name: calibration-sweep
experiment: table2
seed: 1
objects: [creamer_bottle, soap_bar, toilet_paper_roll, microwave_cup]
locations: [B4, C3, C4]
trials: 1
clutter:
  - {object: household/soup_can, location: B2}
  - {object: household/jam_jar, location: D3}
  - {object: household/raisins_box, location: C5, yaw_deg: 90}
table2:
  methods: [extrusion, superquadric]
  paper: [creamer, dove, roll, micro]
  executions: 20
execution:
  sigma_translation: 0.005
  sigma_rotation_deg: 2.0
  sigma_scales: [0, 0.2, 0.5, 1, 2]
