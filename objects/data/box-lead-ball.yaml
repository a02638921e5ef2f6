# The paper's object with a variable centre of mass (section 5.3): a closed wooden box with a
# lead ball loose inside. The paper gives no dimensions.
# Box: 56 x 76 x 100 mm outside (our choice, a small craft box): 76 mm across the fingers so
# that the BH8-280's proximal links meet its faces standing upright (their inner faces are 80 mm
# apart at 90 deg; an 80 mm box is reached by the knuckles within 14 mm of translation), 56 mm
# deep along the palm normal so that the distal links clear its far face (with 80 mm only the
# distal links touched it, at ~1 N, and it was never lifted). The 8 mm walls are thicker than a
# craft box's (4-6 mm) so that the ball does not sink into them at 240 Hz (bullet-fcl-notes: 4 mm
# walls let it sink 5-8 mm). Plywood density 600 kg/m^3 (birch/poplar plywood 450-700): shell
# mass 0.134 kg.
# Ball: lead, rho = 11340 kg/m^3 (CRC Handbook), r = 15 mm -> 0.160 kg. Cavity 40 x 60 x 84 mm
# (half-sizes 20/30/42 mm); the ball starts in the corner of the -x and -z walls (a scenario
# places it where its floor is, see scenarios/paper-box.yaml).
# Frictions: wood against the pads 0.6, lead on wood 0.3: typical values, estimates. Lead is
# nearly inelastic (restitution 0.1, estimate).
name: box-lead-ball
description: >-
  Closed plywood box, 56 x 76 x 100 mm with 8 mm walls (0.13 kg), with a 30 mm lead ball
  (0.16 kg) loose inside; the variable-centre-of-mass object of the paper's third experiment.
shape: box
size:
  x: 0.056
  y: 0.076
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
    start_position: [-0.005, 0.0, -0.027]
