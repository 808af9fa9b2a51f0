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
perception:
  # Normals of the observed cloud from 120 neighbours (the perception default is 20): under the
  # cut's noise (about 1.4 mm along each ray) 20 neighbours span less than a thin wall's two
  # sheets plus the noise, so a mug's or a cup's normals come out random (their cuts found no
  # extrusion at all); 120 see the wall as one slab whose normal is radial, as it is for both sheets.
  normal_neighbours: 120
