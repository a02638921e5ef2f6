# The main job (README): the paper's three objects and two more everyday objects, three
# frictions, two masses, every policy, three seeds shared by every cell (common random numbers:
# the policies meet identical sensor noise and planner errors).
#   5 objects x 3 frictions x 2 masses x 5 policies x 3 seeds = 450 trials.
name: default
scenario: default
seed: 2026
seeds: 3
base:
  sensor.noise_std_kpa: 0.3
  planner.bias_counts: -20
axes:
  - grid:
      object: [tin, plastic-ball, box-lead-ball, soda-can, tennis-ball]
      object.friction: [0.3, 0.5, 0.8]
      object.mass: [0.15, 0.35]
  - grid:
      policy: [open-loop, paper, squeeze, pi, rebaseline]
