# The mesh file does not exist (paths are relative to this file).
experiment: dataset
objects:
  - {name: cup, mesh: nowhere/cup.obj, units: m}
