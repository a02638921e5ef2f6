# A full 500 ml PET water bottle: 65 mm diameter, ~205 mm high, 0.515 kg (500 g of water + ~13 g
# of PET and cap: typical values). The origin is the centre of the body cylinder.
# Geometry: body cylinder (150 mm) + neck capsule (28 mm diameter) whose lower cap sits inside
# the body. Masses per part: the body holds ~498 ml of water (its volume) + PET; the neck holds
# the cap, the thick neck finish and a little water (estimates).
# Friction of PET against the pads: typical value, estimate.
name: bottle
description: Full 500 ml PET water bottle, 65 mm x 204 mm, 0.515 kg.
shape: compound
parts:
  - shape: cylinder        # body
    size: {radius: 0.0325, height: 0.150}
    mass: 0.505
  - shape: capsule         # shoulder and neck
    size: {radius: 0.014, cylinder_length: 0.040}
    pose: {xyz: [0.0, 0.0, 0.095]}
    mass: 0.010
friction: 0.4
rolling_friction: 0.0
spinning_friction: 0.0
restitution: 0.1
