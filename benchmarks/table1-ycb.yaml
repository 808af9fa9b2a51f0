# Table I on real meshes: the YCB / robosuite stand-ins of ../shared/meshes (MANIFEST.yaml's
# paper_standin): apple, milk (robosuite), jam (tomato soup can), raisins (pudding box), creamer
# (robosuite bottle).
name: table1-ycb
experiment: table1
seed: 1
threads: 1   # one trial at a time: fit times without contention, as the paper timed them
objects: [ycb/013_apple, ycb/robosuite_milk, ycb/005_tomato_soup_can, ycb/008_pudding_box, ycb/robosuite_bottle]
locations: [P1, P2, P3, P4, P5]
table1:
  paper: [apple, milk, jam, raisins, creamer]
  inputs: [symmetry, plain]
