# The accuracy experiment on the rotational meshes of ../shared/meshes (YCB scans, robosuite
# bottle). Their axes are not known exactly, so only the surface metrics are reported.
name: accuracy-ycb
experiment: accuracy
seed: 1
objects: [ycb/002_master_chef_can, ycb/005_tomato_soup_can, ycb/006_mustard_bottle, ycb/007_tuna_fish_can,
          ycb/013_apple, ycb/014_lemon, ycb/017_orange, ycb/024_bowl, ycb/025_mug, ycb/065-d_cups, ycb/robosuite_bottle]
locations: [C3]
trials: 10
accuracy:
  views: [cut, kinect]
  methods: [extrusion, visible-only]
cut:
  output_points: 4000   # about the paper's cloud sizes
