# Which policy keeps which object at which friction and mass: a full grid over the catalogue's
# paper objects, three frictions, two masses, every policy, and five seeds shared by all cells
# (common random numbers: policies meet identical sensor noise). 3 x 3 x 2 x 5 x 5 = 450 trials.
name: policies-friction
scenario: default
seed: 2024
seeds: 5
base:
  sensor.noise_std_kpa: 0.3
axes:
  - grid:
      object: [tin, tennis-ball, box-lead-ball]
      object.friction: [0.3, 0.5, 0.8]
      object.mass: [0.15, 0.35]
  - grid:
      policy: [open-loop, paper, squeeze, pi, rebaseline]
