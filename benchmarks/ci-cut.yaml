# CI: the paper's view: cut protocol (30 % surface patch, Kinect noise as if from 1 m, holes) on
# three embedded objects, two trials each; checked against results/baseline/ci-cut.json.
name: ci-cut
experiment: simulate
view: cut
seed: 1
objects: [soup_can, bowl, cereal_box]
trials: 2
outputs: {figures: false}
