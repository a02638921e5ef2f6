# Objects with their own realistic masses (zip: the lists go in parallel), each under the paper
# policy and the PI regulator, 4 seeds: 5 x 2 x 4 = 40 trials.
name: objects-zip
scenario: default
seed: 7
seeds: [1, 2, 3, 4]
axes:
  - zip:
      object: [soda-can, mug, bottle, wooden-block, plastic-ball]
      object.mass: [0.37, 0.30, 0.50, 0.20, 0.05]
  - grid:
      policy: [paper, pi]
