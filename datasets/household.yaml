# The embedded household dataset: procedural objects with real dimensions and exact ground truth.
# symgrasp writes each one as an OBJ file and reads it back through assimp like any other mesh.
# Units: metres. Frames: the object frame (z up, resting on z = 0, centred in x-y).
#
# Each object: name, description, category (rotational | linear), graspable_width (the smallest
# width a parallel jaw can hold it across as it stands: minimum horizontal width for solid
# objects, wall thickness for hollow ones), and exactly one shape:
#   revolve:     {profile: [[r, z], ...], segments: 96}  closed (r, z) polygon, counter-clockwise
#                (outer wall upward); inner walls make it hollow (mug, cup, bowl, roll)
#   spheroid:    {radius: a, half_height: c}             ellipsoid of revolution about z
#   box:         {size: [x, y, z]}
#   rounded_box: {size: [x, y, z], corner_radius: r}     vertical edges rounded
#   extrude:     {polygon: [[u, v], ...], length: L, axis: x|y|z}  prism; for x or y, v is the height
# Stand-ins for the paper's objects: apple, milk, jam, raisins, creamer (Table I); creamer, Dove
# soap, roll, "micro" (microwave cup) (Table II).
dataset: household
description: "Procedural household objects with exact ground truth (symgrasp)"
objects:
  - name: soda_can
    description: "330 ml soda can, 66 mm x 121.5 mm, tapered neck"
    category: rotational
    graspable_width: 0.066
    revolve:
      profile: [[0, 0], [0.026, 0], [0.033, 0.012], [0.033, 0.105], [0.027, 0.119], [0.027, 0.1215], [0, 0.1215]]
  - name: soup_can
    description: "condensed-soup can, 67 mm x 101 mm"
    category: rotational
    graspable_width: 0.067
    revolve:
      profile: [[0, 0], [0.0325, 0], [0.0335, 0.003], [0.0335, 0.098], [0.0325, 0.101], [0, 0.101]]
  - name: jam_jar
    description: "jam jar with a screw lid, 64 mm body, 68 mm lid, 98 mm tall (the paper's jam)"
    category: rotational
    graspable_width: 0.064
    revolve:
      profile: [[0, 0], [0.030, 0], [0.032, 0.003], [0.032, 0.072], [0.029, 0.080], [0.034, 0.081], [0.034, 0.097], [0.033, 0.098], [0, 0.098]]
  - name: creamer_bottle
    description: "coffee-creamer bottle, 60 mm body, 34 mm cap, 155 mm tall (the paper's creamer)"
    category: rotational
    graspable_width: 0.060
    revolve:
      profile: [[0, 0], [0.028, 0], [0.030, 0.004], [0.030, 0.100], [0.024, 0.125], [0.016, 0.135], [0.017, 0.136], [0.017, 0.155], [0, 0.155]]
  - name: mug_body
    description: "mug without its handle, 82 mm x 95 mm, 3.5 mm wall, 8 mm base"
    category: rotational
    graspable_width: 0.0035
    revolve:
      profile: [[0, 0], [0.041, 0], [0.041, 0.095], [0.0375, 0.095], [0.0375, 0.008], [0, 0.008]]
  - name: microwave_cup
    description: "tapered microwave cup, 80 mm base to 96 mm rim, 70 mm tall, 3 mm wall (the paper's micro)"
    category: rotational
    graspable_width: 0.003
    revolve:
      profile: [[0, 0], [0.040, 0], [0.048, 0.070], [0.045, 0.070], [0.037, 0.004], [0, 0.004]]
  - name: bowl
    description: "cereal bowl, 152 mm rim, 55 mm tall, 4 mm wall"
    category: rotational
    graspable_width: 0.004
    revolve:
      profile: [[0, 0], [0.035, 0], [0.050, 0.010], [0.061, 0.022], [0.069, 0.036], [0.074, 0.048], [0.076, 0.055],
                [0.072, 0.055], [0.070, 0.048], [0.065, 0.036], [0.057, 0.024], [0.046, 0.014], [0.032, 0.006], [0, 0.006]]
  - name: apple
    description: "apple-like fruit, 75 mm wide, 72 mm tall (the paper's apple)"
    category: rotational
    graspable_width: 0.075
    spheroid: {radius: 0.0375, half_height: 0.036}
  - name: toilet_paper_roll
    description: "hollow toilet-paper roll, 112 mm outside, 40 mm core, 100 mm tall (the paper's roll)"
    category: rotational
    graspable_width: 0.036
    revolve:
      profile: [[0.020, 0], [0.056, 0], [0.056, 0.100], [0.020, 0.100]]
  - name: milk_carton
    description: "half-pint milk carton with a gable top, 65 x 65 mm, 200 mm tall (the paper's milk)"
    category: linear
    graspable_width: 0.065
    extrude:
      polygon: [[-0.0325, 0], [0.0325, 0], [0.0325, 0.170], [0, 0.200], [-0.0325, 0.170]]
      length: 0.065
      axis: y
  - name: raisins_box
    description: "snack raisins box, 65 x 30 x 90 mm (the paper's raisins)"
    category: linear
    graspable_width: 0.030
    box: {size: [0.065, 0.030, 0.090]}
  - name: soap_bar
    description: "rounded soap bar lying flat, 90 x 60 x 30 mm (the paper's Dove soap)"
    category: linear
    graspable_width: 0.060
    rounded_box: {size: [0.090, 0.060, 0.030], corner_radius: 0.015}
  - name: cereal_box
    description: "cereal box, 190 x 70 x 280 mm"
    category: linear
    graspable_width: 0.070
    box: {size: [0.190, 0.070, 0.280]}
  - name: triangular_prism
    description: "triangular prism lying on a face (a chocolate-bar box), 60 mm sides, 200 mm long"
    category: linear
    graspable_width: 0.060
    extrude:
      polygon: [[-0.030, 0], [0.030, 0], [0, 0.05196]]
      length: 0.200
      axis: y
