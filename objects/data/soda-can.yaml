# A full 330 ml drink can (European standard can: 66 mm diameter, 115 mm height).
# Mass: 330 ml of drink at ~1.0-1.04 g/ml + ~13 g of aluminium = 0.35 kg: typical value.
# The liquid does not turn with the can about its axis, so the true Izz felt in fast spins is
# lower than the rigid value computed here; grasping is insensitive to it (estimate).
# Friction of lacquered aluminium against the pads: typical value, estimate.
name: soda-can
description: Full 330 ml aluminium drink can, 66 mm x 115 mm, 0.35 kg.
shape: cylinder
size:
  radius: 0.033
  height: 0.115
mass: 0.35
friction: 0.4
rolling_friction: 0.0
spinning_friction: 0.0
restitution: 0.1
