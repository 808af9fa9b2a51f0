# Step 1 of the capture benchmark: the shared meshes simulated as a real capture set (the layout
# and statistics of the paper's authors' Kinect captures: 1.0-1.1 m from the sensor, a 2.5 mm
# voxel grid, the lowest 10 mm above the table cut away, camera-frame PCD and plane files,
# truth.yaml). Step 2, benchmarks/captures-sim.yaml, runs the captures experiment on the folder:
#   scripts/bench run --config benchmarks/captures-sim-make.yaml
#   scripts/bench run --config benchmarks/captures-sim.yaml
name: captures-sim-make
experiment: simulate
seed: 1
objects: [ycb/*]
# The camera 0.15 m farther back and 5 cm higher than the default puts rows C and D 1.03-1.10 m away.
camera: {position: [-0.30, 0, 0.80], look_at: [0.40, 0, 0]}
locations: [C2, C3, C4, D2, D4]
outputs: {figures: false, clouds: false, captures: true}
captures:
  cut_bottom_mm: 10
  voxel: 0.0025
