# 10 000 trials for timing `fingerbench report` (issue 4, target: under 30 s), meant for the fake
# trial (no physics; stops are given a fake counterfactual verdict):
#   fingerbench sweep sweeps/report-10k.yaml --fake-trials --jobs 2 --out /tmp/report-10k.sqlite
#   time fingerbench report /tmp/report-10k.sqlite --out /tmp/report-10k
# 5 policies x 2 objects x 100 random (friction, mass, noise) x 10 seeds = 10 000 trials.
name: report-10k
scenario: default
seed: 10000
seeds: 10
axes:
  - grid:
      policy: [open-loop, paper, squeeze, pi, rebaseline]
  - grid: {object: [tin, soda-can]}
  - random:
      samples: 100
      params:
        object.friction: {uniform: [0.2, 1.0]}
        object.mass: {uniform: [0.1, 0.5]}
        sensor.noise_std_kpa: {log_uniform: [0.05, 2.0]}
