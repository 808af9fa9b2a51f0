# Smoke run: every embedded household object through the dataset experiment (seconds).
# Later issues extend it with the simulator, completion and grasping.
name: smoke
experiment: dataset
seed: 1
objects: [household/*]
