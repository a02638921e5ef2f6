# The Slurm test's sweep (tests/slurm/run.sh): 8 short real trials of the paper's cylinder task on
# a 5 mm path, 2 per shard of 4, so a whole array runs in well under a minute on 2 cores.
name: slurm-tiny
scenario: paper-cylinder
seed: 3
seeds: 2
base:
  path.translate_m: [0, 0, 0.005]
axes:
  - grid:
      policy: [paper, open-loop]
      object.friction: [0.4, 0.8]
