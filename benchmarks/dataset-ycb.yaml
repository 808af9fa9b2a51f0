# The dataset experiment on the 22 shared meshes (YCB scans and robosuite models).
# Needs ../shared/meshes (or --meshes DIR, or SYMGRASP_MESHES).
name: dataset-ycb
experiment: dataset
seed: 1
objects: [ycb/*]
