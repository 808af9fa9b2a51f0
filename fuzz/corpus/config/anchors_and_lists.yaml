# Seed: nested mappings, flow and block lists, anchors and aliases, quoted scalars, numbers.
name: "seed run"
experiment: simulate
seed: 0x10
threads: 0
objects:
  - soda_can
  - household/*
  - {name: cup, mesh: 'meshes/cup.obj', units: mm, up: -y, scale_to: 0.1, category: rotational}
locations: [C3, P1, B4]
camera: &cam
  fx: 525.0
  position: [-0.15, 0, 0.75]
  look_at: [0.35, 0, 0.0e0]
sensor:
  noise: nguyen
  shadow: true
  hole_radius_min: .5
clutter:
  - {object: household/soup_can, location: D2, yaw_deg: -30}
profile: [[0.0, 0.0], [0.03, 0.0], [0.03, 0.1]]
copy: *cam
empty: {}
text: |
  a literal
  block
