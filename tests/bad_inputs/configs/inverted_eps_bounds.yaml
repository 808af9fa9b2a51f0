# eps_min above eps_max: each value is in range, the pair is not; bench refuses the config (exit 2).
experiment: table1
objects: [soda_can]
locations: [C3]
superquadric:
  eps_min: 1.5
  eps_max: 0.5
