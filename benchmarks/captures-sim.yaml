# Step 2 of the capture benchmark: the captures experiment on the folder that
# benchmarks/captures-sim-make.yaml writes (results/captures-sim-make/captures), as it would run on
# a real sensor's capture set: the stored table planes (facing away from the sensor, as real sets
# store them) turned toward it, every view completed as bench complete completes it, and the
# truth.yaml the simulator wrote for accuracy and completeness.
name: captures-sim
experiment: captures
seed: 1
split: name-halves   # tuning half and held-aside half, as benchmarks/generalization-*.yaml
captures:
  folder: ../results/captures-sim-make/captures
  methods: [superquadric+symmetry, superquadric, extrusion]
