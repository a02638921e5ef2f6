# The main job (README): how far each policy carries an object as the planner's error and the
# path length grow.
#
# Planner error: a bias of planner.bias_counts added to each finger's count at every 1 mm planned
# step, so it accumulates along the path (planner.hpp, PlannerErrorModel). Negative opens the
# fingers: after the lift each finger is retargeted a squeeze margin of ~980 counts past where it
# stalled (grasp.close_overshoot_counts: the drive's proportional band at its ceiling), and the
# bias eats into that margin at |bias| counts per mm moved. Levels 0, -40, -80, -160 counts per
# mm use up 0, 4, 8 and 16 % of the margin per mm (at ~1.5 um of fingertip travel per count, 70 +
# 50 mm links: 0, 60, 120 and 240 um of opening per mm moved); -160 spends the whole margin over
# the 6 mm path. No planner noise (planner.noise_counts 0): the zero level is the exact planner.
#
# Path length: path.translate_m across the hand towards F1/F2 (palm -y, the planner's default
# direction), 2, 4 and 6 mm in 1 mm planned steps, all within the nominal planner's reach of the
# three objects. path.steps only sets how slowly the path is executed: 30 frames (1 s at 30 Hz)
# per mm for every length, about the pace of the paper's tin task (30 mm in 28 s), so length and
# speed are not confounded.
#
# Objects: the paper's three (the tin, the plastic ball, the box with the lead ball) and the soda
# can, presented as the paper scenarios do (scenarios/paper-*.yaml say why): standing objects
# from the side on the table, the ball on a 20 mm stand with F1/F2 opposite F3 (spread 0), the
# box from above on a 20 mm pedestal; each at its catalogue mass and friction. Left out: the wooden
# block (the planner's path ends at 4 mm, F3's contact past its fingertip), and the old friction
# (0.3/0.5/0.8) and mass axes, to keep the main job under 6 minutes on 2 cores: one object at one
# friction is 4 x 3 x 5 x 3 = 180 trials. Measured (README): the three objects without the box
# took 2 min 07 s on 2 quiet cores, with most trials ending early in a drop or a stop at the first
# waypoint; the budget keeps room for trials that run their whole path once the physics holds
# the objects (a second friction would double it).
#   4 objects x 4 errors x 3 lengths x 5 policies x 3 seeds = 720 trials.
# Three seeds shared by every cell (common random numbers: the policies meet identical sensor
# noise).
name: default
scenario: default
seed: 2026
seeds: 3
base:
  sensor.noise_std_kpa: 0.3
  planner.noise_counts: 0
axes:
  - zip:
      object: [tin, plastic-ball, box-lead-ball, soda-can]
      hand.presentation: [side, side, top, side]
      hand.spread_deg: [0, 0, 0, 0]
      table.half_extent_m: [0.5, 0.01, 0.01, 0.5]
      table.thickness_m: [0.05, 0.2, 0.2, 0.05]
  - grid:
      planner.bias_counts: [0, -40, -80, -160]
  - zip:
      path.translate_m: [[0, -0.002, 0], [0, -0.004, 0], [0, -0.006, 0]]
      path.steps: [60, 120, 180]
  - grid:
      policy: [open-loop, paper, squeeze, pi, rebaseline]
