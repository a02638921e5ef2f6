# A tennis ball. ITF Rules of Tennis, appendix I: diameter 6.54-6.86 cm, mass 56.0-59.4 g,
# rebound 135-147 cm when dropped from 254 cm -> restitution sqrt(141/254) = 0.75.
# Inertia: thick shell (rubber core + felt, ~6 mm), I = 2/5 m (R^5 - r^5)/(R^3 - r^3) with
# R = 33.5 mm, r = 27.5 mm -> 0.56 m R^2 = 3.64e-5 kg m^2 (estimate).
# Friction of felt against the pads: typical value, estimate; the felt also resists rolling.
name: tennis-ball
description: Tennis ball (ITF), 67 mm diameter, 57.7 g.
shape: sphere
size:
  radius: 0.0335
mass: 0.0577
inertia: [3.64e-5, 3.64e-5, 3.64e-5]
friction: 0.6
rolling_friction: 0.002
spinning_friction: 0.001
restitution: 0.75
