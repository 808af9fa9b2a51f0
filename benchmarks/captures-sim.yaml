# The capture benchmark in one run: the shared meshes simulated as a real capture set (the layout
# and statistics of real segmented Kinect captures: 1.0-1.1 m from the sensor, a 2.5 mm voxel grid,
# the lowest 10 mm above the table cut away; camera-frame PCDs, plane files stored facing away from
# the sensor, truth.yaml, sizes.yaml) into results/captures-sim/captures, then the captures
# experiment on that folder exactly as it runs on a real sensor's: the planes turned toward the
# sensor, every view completed as bench complete completes it, truth for accuracy and completeness.
#   scripts/bench run --config benchmarks/captures-sim.yaml
name: captures-sim
experiment: captures
seed: 1
split: name-halves   # tuning half and held-aside half, as benchmarks/generalization-*.yaml
objects: [ycb/*]
# The camera 0.15 m farther back and 5 cm higher than the default puts rows C and D 1.03-1.10 m away.
camera: {position: [-0.30, 0, 0.80], look_at: [0.40, 0, 0]}
locations: [C2, C3, C4, D2, D4]
captures:
  simulate: true
  cut_bottom_mm: 10
  voxel: 0.0025
  methods: [superquadric+symmetry, superquadric, extrusion]
