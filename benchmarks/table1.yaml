# The paper's Table I: superquadric fitting time with (symmetry) and without (plain) mirroring,
# five embedded stand-ins for the paper's objects at the five placements P1-P5 (50 rows).
name: table1
experiment: table1
seed: 1
threads: 1   # one trial at a time: fit times without contention, as the paper timed them
objects: [apple, milk_carton, jam_jar, raisins_box, creamer_bottle]
locations: [P1, P2, P3, P4, P5]
table1:
  paper: [apple, milk, jam, raisins, creamer]
  inputs: [symmetry, plain]
