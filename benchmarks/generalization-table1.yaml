# Generalization of the superquadric pipelines: every mesh of the shared household set (YCB scans
# and robosuite models, $SYMGRASP_MESHES or ../shared/meshes), each at the placements P1-P5, three
# simulated Kinect frames each, the table known (as perceived). The objects are split by name: the
# first half in sorted order is the tuning half (parameters are chosen on it), the second is held
# aside and reported beside it; a default never moves because of the held half. Rotational and
# linear objects carry the thresholds; irregular ones are read against the oracle, one
# superquadric fitted to samples of the whole true surface (what a superquadric can represent).
name: generalization-table1
experiment: table1
seed: 1
objects: [ycb/*]
locations: [P1, P2, P3, P4, P5]
trials: 3
split: name-halves
table1:
  inputs: [symmetry, plain, oracle]
