# Table I without the table prior (an ablation, not in the paper): the superquadric may reach below
# the perceived table (superquadric.rest_on_table: false), with (symmetry) and without (plain)
# mirroring, five embedded stand-ins at P1-P5 (50 rows). The default, benchmarks/table1.yaml, rests
# every superquadric on the table it stands on.
name: table1-noprior
experiment: table1
seed: 1
threads: 1   # one trial at a time: fit times without contention, as the paper timed them
objects: [apple, milk_carton, jam_jar, raisins_box, creamer_bottle]
locations: [P1, P2, P3, P4, P5]
table1:
  paper: [apple, milk, jam, raisins, creamer]
  inputs: [symmetry, plain]
superquadric:
  rest_on_table: false
