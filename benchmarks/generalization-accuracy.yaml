# Generalization of the extrusion pipeline: every mesh of the shared household set (YCB scans and
# robosuite models, $SYMGRASP_MESHES or ../shared/meshes), simulated Kinect frames at the
# placements P1-P5, three trials each, the table known (as perceived), beside the observed points
# alone. The objects are split by name: the first half in sorted order is the tuning half
# (parameters are chosen on it), the second is held aside and reported beside it; a default never
# moves because of the held half. Rotational and linear objects carry the thresholds.
name: generalization-accuracy
experiment: accuracy
seed: 1
objects: [ycb/*]
locations: [P1, P2, P3, P4, P5]
trials: 3
split: name-halves
accuracy:
  views: [kinect]
  methods: [extrusion, visible-only]
  density_figures: false
