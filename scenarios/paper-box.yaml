# The paper's third experiment (section 5.3): a wooden box with a lead ball inside; the
# translation eventually makes the ball roll to the other side (centre of mass moves).
# Schema: scenarios/README.md. Shared choices (hold, compliant layer, planner) as in
# paper-cylinder.yaml, for the same reasons.
name: paper-box
description: Translation of a box with a loose lead ball; expected to stop on a pressure change.
object: box-lead-ball
object_overrides:
  # Presented from above (hand.presentation: top) the box's floor is its -x wall (gravity along
  # the palm normal); the ball starts there against the +y wall, F3's side.
  "inner_masses.0.start_position": [-0.005, 0.015, 0.0]
  # Bullet's rolling friction is a lever arm: the ball starts rolling when tan(tilt) > 0.0005 m /
  # 0.015 m, at 1.9 deg (a rolling-resistance coefficient of 0.03 for soft lead on plywood,
  # estimate). The box is level after the lift (0.4 deg), so the ball stays put until the path
  # has tilted the floor past 1.9 deg.
  "inner_masses.0.rolling_friction": 0.0005
policy: paper
thresholds:
  # Readjustment and safety: the paper's. Change thresholds (not in the paper), from open-loop
  # runs of this trajectory at planner biases 0 to -700 counts per step (no readjustments, so
  # the paper policy sees the same frames up to its stop): before the roll the frame-to-frame
  # jumps stay within 5.6 / 21 / 2.1 kPa (F1/F2/F3; F2's 21 kPa is the box starting to turn in
  # the grasp, ~1 s before the ball moves); while the ball rolls F1 jumps by 12-49 kPa and F2 by
  # 23-60 kPa. F1's 9 kPa detects the roll; F2's 25 stays above the turn; F3's 4 is above its
  # 2.1 kPa but close (at bias -550 it stopped before the roll).
  # A narrow setting: with the ball's rolling friction at 0.001-0.003, its start 5-15 mm along
  # the box, or glibc's SSE2 libm, an F1/F2 load shift before the roll exceeds F1's 9 kPa first.
  F1: {readjust_kpa: 20, safety_kpa: 5, change_kpa: 9}
  F2: {readjust_kpa: 20, safety_kpa: 5, change_kpa: 25}
  F3: {readjust_kpa: 30, safety_kpa: 20, change_kpa: 4}
  max_readjustments: 8
  torque_increment_nm: 0.02
  contact_floor_kpa: 1.0
hand:
  tactile_layout: pps
  # From above, with the box on a pedestal (table below): F1 and F2 side by side, F3 opposite,
  # the proximal links upright on the box's 76 mm faces. With the hand presented from the side
  # the box barely tilts under any planned path (its floor stayed within 0.05 deg), so the ball
  # never rolled; from above the planned rotation about the fingers' joint axes tilts it.
  presentation: top
  # 1 N*m: 37 / 57 / 48 kPa after the lift (F1/F2 above 20 kPa: no early readjustment). At
  # 0.6-0.7 N*m only F3 readjusts; at 0.5 N*m F3 (27 kPa) sits under its 30 kPa
  # readjustment threshold and its readjustments (position steps under the hold) cancel the
  # planned opening until the increments run out and the task stops on F3 weak contact.
  grasp_torque_nm: 1.0
tactile:
  layer_thickness_mm: 3
  layer_exponent: 0.5
table:
  # A 20 mm pedestal under the box, so that the fingers closing from above pass beside it (on
  # the full table they stopped against it at 6 deg; on a 40 mm pedestal, at ~106,500 counts
  # before touching the box, since the fingertips pass under it within 20 mm of its axis).
  half_extent_m: 0.01
  thickness_m: 0.2
path:
  # 14 mm across the hand towards F3 with a 14 deg rotation about the palm's -x (the fingers'
  # joint axes): F1/F2 close, F3 opens, and the box's floor tilts down towards F1/F2, so the
  # ball leaves F3's wall once the tilt passes 1.9 deg and rolls across the 60 mm cavity.
  # The ball rolls during the fourth planned step; the remaining steps are what the open-loop
  # baseline goes on to execute: at 12 mm + 12 deg it still held the box (5.5 mm slip), at
  # 14 + 14 its grasp gives out during the last step and it drops the box (from step 15 F3's
  # joint range cannot follow the path).
  translate_m: [0.0, 0.014, 0.0]
  rotate_deg: 14
  axis: [-1, 0, 0]
  plan_step_mm: 1.0
  plan_step_deg: 1.0
  # 67.5 frames (2.25 s) per planned step, as before the path was lengthened from 12 to 14
  # steps, so the paper policy's run up to its stop is unchanged. The paper's change comes at
  # t = 27-28 s; here the ball rolls after 10.3 s.
  steps: 945
planner:
  reference: nominal
  # The planner's accumulated error (the paper's "small errors"): 400 counts (0.1 N*m of squeeze
  # at the hold's stiffness) more open per planned step. F1/F2 close along this path and sit at
  # their torque ceiling, so it loosens F3 (and lets the box go towards it) rather than F1/F2.
  bias_counts: -400
physics:
  # A lead ball in a box: the notes measured it sinking into walls at 240 Hz; 8 mm walls hold
  # (objects/data/box-lead-ball.yaml), so 240 Hz is kept for speed.
  rate_hz: 240
task:
  timeout_s: 90
