# A smoke-test sweep: 2 policies x 2 frictions x 2 seeds = 8 trials of the paper's tin.
#   fingerbench sweep sweeps/quick.yaml --jobs 2 --out results/quick.sqlite --report results/quick
name: quick
scenario: default
seed: 1
seeds: 2
axes:
  - grid:
      policy: [paper, open-loop]
      object.friction: [0.4, 0.8]
