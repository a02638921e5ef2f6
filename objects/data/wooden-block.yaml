# A toy building block of beech, 50 x 50 x 100 mm. Beech density 680-750 kg/m^3 (Wood Handbook,
# USDA FPL-GTR-190, at 12 % moisture) -> 720 kg/m^3, 0.18 kg.
# Friction of planed wood against the pads: typical value, estimate.
name: wooden-block
description: Solid beech block, 50 x 50 x 100 mm, 0.18 kg.
shape: box
size:
  x: 0.050
  y: 0.050
  z: 0.100
density: 720
friction: 0.6
rolling_friction: 0.0
spinning_friction: 0.0
restitution: 0.2
