# The paper's Table II: four embedded stand-ins for the paper's creamer, Dove soap, roll and
# "micro" cup at B4, C3 and C4 among clutter; completed by extrusions and by symmetry +
# superquadric, grasps planned for the LWA3, 20 simulated executions per cell with calibration
# noise (σ = 5 mm, 2°), each judged three ways (physics, geometric, force-closure). 24 cells,
# 480 executions, 1440 rows.
name: table2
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
