# The paper's accuracy experiment (§V-A) on the embedded rotational objects: 10 random 30 % cuts
# each (Kinect-like noise as if from 1 m, holes), plus full simulated Kinect frames at two cells;
# the extrusion completion and the visible-only reference on the same data.
name: accuracy
experiment: accuracy
seed: 1
objects: [soda_can, soup_can, jam_jar, creamer_bottle, mug_body, microwave_cup, bowl, apple, toilet_paper_roll]
locations: [C3, B4]
trials: 10
accuracy:
  views: [cut, kinect]
  methods: [extrusion, visible-only]
cut:
  output_points: 4000   # about the paper's cloud sizes
