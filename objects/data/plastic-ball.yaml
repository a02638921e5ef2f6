# The paper's sphere (section 5.2): a plastic ball. The paper gives no dimensions.
# Size and mass: an 85 mm hard-plastic ball with a 3 mm wall, 0.15 kg: typical value, estimate.
# Inertia: thick spherical shell, I = 2/5 m (R^5 - r^5) / (R^3 - r^3) with R = 42.5 mm,
# r = 39.5 mm, m = 0.15 kg -> 1.685e-4 kg m^2 (a solid ball would give 2/5 m R^2 = 1.08e-4).
# The collision shape is a solid sphere: nothing moves inside, so the shell need not be modelled.
# Friction of plastic against the pads: typical value, estimate.
name: plastic-ball
description: >-
  Hard hollow plastic ball, 85 mm diameter, 0.15 kg; the sphere of the paper's second experiment.
shape: sphere
size:
  radius: 0.0425
mass: 0.15
inertia: [1.685e-4, 1.685e-4, 1.685e-4]
friction: 0.5
rolling_friction: 0.0005
spinning_friction: 0.0
restitution: 0.3
