# The paper's cylinder (section 5.1): a closed, full food tin. The paper gives no dimensions.
# Size: the US "300 x 407" can (3 0/16 in diameter x 4 7/16 in height = 76.2 x 112.7 mm), a
# common size for 15 oz (425 g) food cans (can-size tables of the Can Manufacturers Institute).
# Mass: 425 g of contents minus headspace + about 40 g of tin-plate: typical value, estimate.
# Friction of tin-plate against the pads' elastomer: typical value, estimate (0.4-0.6).
name: tin
description: >-
  Closed, full food tin (US 300x407 can, 76 mm x 113 mm, 0.44 kg); the cylinder of the paper's
  first experiment.
shape: cylinder
size:
  radius: 0.0381
  height: 0.1127
mass: 0.44
friction: 0.5
rolling_friction: 0.0
spinning_friction: 0.0
restitution: 0.1
