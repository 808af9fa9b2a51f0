# CI: rotational extrusions on three embedded objects, 3 cuts each and one Kinect frame;
# checked against results/baseline/ci-accuracy.json.
name: ci-accuracy
experiment: accuracy
seed: 1
objects: [soup_can, creamer_bottle, bowl]
locations: [C3]
trials: 3
accuracy:
  views: [cut, kinect]
  methods: [extrusion, visible-only]
cut:
  output_points: 4000
