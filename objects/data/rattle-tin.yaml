# A second variable-centre-of-mass object: an empty, closed 300 x 407 food tin (76.2 x 112.7 mm,
# see tin.yaml) with a 25 mm steel ball loose inside.
# Walls: real tin-plate is ~0.2 mm; 4 mm is used so that the ball cannot tunnel at 240 Hz. The
# mass is given (an empty can with lid weighs ~50 g: typical value), so the thicker wall only
# changes the geometry, not the mass.
# Ball: steel, rho = 7850 kg/m^3, r = 12.5 mm -> 0.064 kg, resting on the centre of the floor.
name: rattle-tin
description: >-
  Empty closed food tin (76 mm x 113 mm, 50 g) with a 25 mm steel ball (64 g) loose inside.
shape: cylinder
size:
  radius: 0.0381
  height: 0.1127
hollow:
  wall_thickness: 0.004
  segments: 32
mass: 0.05
friction: 0.5
rolling_friction: 0.0
spinning_friction: 0.0
restitution: 0.1
inner_masses:
  - radius: 0.0125
    density: 7850
    friction: 0.3
    rolling_friction: 0.001
    restitution: 0.3
    start_position: [0.0, 0.0, -0.03985]
