# The paper's object with a variable centre of mass (section 5.3): a closed wooden box with a
# lead ball loose inside. The paper gives no dimensions.
# Box: 80 x 80 x 100 mm outside; the 8 mm walls are thicker than a craft box's (4-6 mm) so that
# the ball does not sink into them at 240 Hz (bullet-fcl-notes: 4 mm walls let it sink 5-8 mm).
# Plywood density 600 kg/m^3 (birch/poplar plywood 450-700): shell mass 0.178 kg.
# Ball: lead, rho = 11340 kg/m^3 (CRC Handbook), r = 15 mm -> 0.160 kg. It starts resting on
# the floor of the cavity against the -x wall (cavity 64 x 64 x 84 mm, half-sizes 32/32/42 mm).
# Frictions: wood against the pads 0.6, lead on wood 0.3: typical values, estimates. Lead is
# nearly inelastic (restitution 0.1, estimate).
name: box-lead-ball
description: >-
  Closed plywood box, 80 x 80 x 100 mm with 8 mm walls (0.18 kg), with a 30 mm lead ball
  (0.16 kg) loose inside; the variable-centre-of-mass object of the paper's third experiment.
shape: box
size:
  x: 0.080
  y: 0.080
  z: 0.100
hollow:
  wall_thickness: 0.008
density: 600
friction: 0.6
rolling_friction: 0.0
spinning_friction: 0.0
restitution: 0.1
inner_masses:
  - radius: 0.015
    density: 11340
    friction: 0.3
    rolling_friction: 0.001
    restitution: 0.1
    start_position: [-0.017, 0.0, -0.027]
