# A standard 11 oz (325 ml) ceramic mug, empty: 82 mm diameter, 95 mm high, 0.33 kg (typical
# catalogue values for sublimation-blank mugs, 300-350 g).
# Geometry: body cylinder + a handle of a vertical capsule (the grip) joined to the body by two
# horizontal struts; the handle spans 20 mm out from the body.
# Masses per part (estimates): the handle is ~18 % of an empty mug's mass. The body is modelled
# as a solid cylinder of the body's mass, so its inertia is somewhat low for an empty mug whose
# mass sits in its 5-6 mm wall (estimate).
# Friction of glazed ceramic against the pads: typical value, estimate.
name: mug
description: Empty 11 oz ceramic mug with a handle, 82 mm x 95 mm, 0.33 kg.
shape: compound
parts:
  - shape: cylinder        # body
    size: {radius: 0.041, height: 0.095}
    mass: 0.27
  - shape: capsule         # grip of the handle, vertical
    size: {radius: 0.0065, cylinder_length: 0.045}
    pose: {xyz: [0.0605, 0.0, 0.0]}
    mass: 0.036
  - shape: box             # upper strut
    size: {x: 0.0135, y: 0.012, z: 0.010}
    pose: {xyz: [0.04725, 0.0, 0.028]}
    mass: 0.012
  - shape: box             # lower strut
    size: {x: 0.0135, y: 0.012, z: 0.010}
    pose: {xyz: [0.04725, 0.0, -0.028]}
    mass: 0.012
friction: 0.4
rolling_friction: 0.0
spinning_friction: 0.0
restitution: 0.1
