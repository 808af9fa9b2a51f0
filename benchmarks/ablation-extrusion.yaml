# Ablation of the rotational extrusion pipeline on the tall embedded solids of revolution: the
# grid energy (eq. 3) against the exact kernel density, grid sizes 5/10/20/30, with and without
# the hill climbing (RANSAC axis alone), with and without the table-normal start, Poisson against lathe meshes; one table of error and time
# (accuracy.md), the same cuts and frames for every variant.
name: ablation-extrusion
experiment: accuracy
seed: 1
objects: [soda_can, soup_can, jam_jar, creamer_bottle, toilet_paper_roll]
locations: [C3]
trials: 4
cut:
  output_points: 4000
accuracy:
  views: [cut, kinect]
  methods: [extrusion, visible-only]
  ablation:
    - {name: grid30-lathe, energy: grid, grid_cells: 30, mesh: lathe}
    - {name: grid20, grid_cells: 20}
    - {name: grid10, grid_cells: 10}
    - {name: grid5, grid_cells: 5}
    - {name: kde, energy: kde}
    - {name: ransac-only, max_evaluations: 0, table_start: false}
    - {name: no-table-start, table_start: false}
    - {name: grid30-poisson, mesh: poisson}
