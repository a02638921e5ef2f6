# The main job (README): the paper's three objects and two more everyday objects, three
# frictions, two masses, every policy, three seeds shared by every cell (common random numbers:
# the policies meet identical sensor noise and planner errors).
#   5 objects x 3 frictions x 2 masses x 5 policies x 3 seeds = 450 trials.
# Each object is presented as its paper scenario does (scenarios/paper-*.yaml say why): the ball
# on a 20 mm stand with F1/F2 opposite F3 (spread 0), the box from above on a 40 mm pedestal, the
# standing objects from the side on the table.
name: default
scenario: default
seed: 2026
seeds: 3
base:
  sensor.noise_std_kpa: 0.3
  planner.bias_counts: -20
axes:
  - zip:
      object: [tin, plastic-ball, box-lead-ball, soda-can, wooden-block]
      hand.presentation: [side, side, top, side, side]
      hand.spread_deg: [0, 0, 0, 0, 0]
      table.half_extent_m: [0.5, 0.01, 0.02, 0.5, 0.5]
      table.thickness_m: [0.05, 0.2, 0.2, 0.05, 0.05]
  - grid:
      object.friction: [0.3, 0.5, 0.8]
      object.mass: [0.15, 0.35]
  - grid:
      policy: [open-loop, paper, squeeze, pi, rebaseline]
