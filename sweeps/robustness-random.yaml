# Robustness of the paper policy to sensing and planning errors: 40 random draws (deterministic
# from `seed`) of sensor noise, planner bias and friction, each with 2 seeds = 80 trials.
name: robustness-random
scenario: paper-cylinder
seed: 99
seeds: 2
axes:
  - random:
      samples: 40
      params:
        sensor.noise_std_kpa: {log_uniform: [0.05, 3.0]}
        planner.bias_counts: {uniform_int: [-300, 300]}
        object.friction: {uniform: [0.3, 1.0]}
