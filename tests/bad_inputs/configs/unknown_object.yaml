# The household dataset has no teapot.
experiment: dataset
objects: [household/teapot]
