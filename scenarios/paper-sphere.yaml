# The paper's second experiment (section 5.2): a plastic ball translated in a three-finger grasp.
# Schema: scenarios/README.md. Shared choices (hold, compliant layer, planner) as in
# paper-cylinder.yaml, for the same reasons. Every other value that is not the paper's is our
# choice; why is said next to it (the variants we tried: see the sphere report in issue 3).
name: paper-sphere
description: Translation of a plastic ball (sphere); expected to complete with F3 readjustments.
object: plastic-ball
policy: paper
thresholds:
  # Readjustment and safety: the paper's. Change thresholds (not in the paper): a rigid ball has
  # no moving mass, so they only need to stay above the jumps a rigid ball causes: a planner step
  # plus readjustments (up to ~16 kPa on F1/F2, ~5 kPa on F3 in our runs) and, on F1, its contact
  # rolling from the distal onto the proximal pad as F1 opens (one frame, ~22 kPa): 1.5x that.
  F1: {readjust_kpa: 15, safety_kpa: 10, change_kpa: 35}
  F2: {readjust_kpa: 15, safety_kpa: 10, change_kpa: 35}
  F3: {readjust_kpa: 30, safety_kpa: 20, change_kpa: 30}
  max_readjustments: 8
  torque_increment_nm: 0.02
  contact_floor_kpa: 1.0
hand:
  tactile_layout: pps
  # The hand presented from the side, as for the tin (palm vertical, F1 below F2, F3 opposite):
  # gravity acts across the fingers, so a squeeze that decays lets the ball roll off F1 and
  # drop, as the paper says of planners without readjustment. From the top the fingers cage the
  # ball below its equator and it cannot fall; with F3 up the ball just rests on F1 and F2.
  presentation: side
  # F1 and F2 parallel, opposite F3 (as for the tin): F3 carries the force of both, the paper's
  # 2:1 ratio of thresholds. At 60 deg (three fingers 120 deg apart) F1/F2 reach the ball only
  # with their fingertips (knuckles ~79 mm from its centre vs F3's ~36 mm) and it squirts out.
  spread_deg: 0
  # Closing torque: gives ~29 / 29 / 23 kPa on F1/F2/F3 after the lift, F3 just below its
  # readjustment threshold. 0.22 N*m left F3 at 18 kPa, which 8 increments could not lift above
  # its safety threshold (weak-contact stop at the first step).
  grasp_torque_nm: 0.25
grasp:
  # Palm frame: 8 mm above the F1/F2 midline (towards F2), 15 mm above the palm. A ball touches
  # the parallel F1 and F2 only with their link edges, 25 mm off its centre; centred, F1 below
  # carries all the weight and F2 above loses contact. 8 mm up, F2 touches nearer the ball's
  # equator and keeps its contact (0.006-0.010 m also completed or held in our runs).
  object_in_palm_m: [0.008, 0.0, 0.1175]
table:
  # A ball does not stand on a flat table: it sits on a narrow stand (a 20 mm square column,
  # like an egg cup or a display stand), so F1, whose closing plane passes 33 mm below the
  # ball's centre, reaches under the ball without touching the table.
  half_extent_m: 0.01
  thickness_m: 0.2
tactile:
  layer_thickness_mm: 3
  layer_exponent: 0.5
path:
  # 12 mm across the hand towards F1/F2 (palm -y): F1/F2 open, F3 follows. The paper gives no
  # length; with 15 and 20 mm the task stopped at ~14 mm on a pressure change (F1's contact
  # crossing pads while F2 sits at the sensor's 140 kPa), which the paper's ball task does not.
  translate_m: [0.0, -0.012, 0.0]
  plan_step_mm: 1.0
  steps: 660  # 22 s at 30 Hz, the paper's t = 28-50 s of planner steps
planner:
  reference: nominal
task:
  timeout_s: 90
