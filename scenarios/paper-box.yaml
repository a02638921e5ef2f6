# The paper's third experiment (section 5.3): a wooden box with a lead ball inside; the
# translation eventually makes the ball roll to the other side (centre of mass moves).
# Schema: scenarios/README.md. Shared choices (hold, compliant layer, planner) as in
# paper-cylinder.yaml, for the same reasons.
name: paper-box
description: Translation of a box with a loose lead ball; expected to stop on a pressure change.
object: box-lead-ball
object_overrides:
  # The ball rests against the cavity's -x wall (the catalogue's start); rolling friction of lead
  # on plywood 0.001 (estimate), so that a tilt of a few degrees starts it rolling.
  "inner_masses.0.rolling_friction": 0.001
policy: paper
thresholds:
  # Readjustment and safety: the paper's. Change thresholds (not in the paper): the 0.16 kg ball
  # crossing the 64 mm cavity moves the centre of mass by ~15 mm and shifts ~1.5 N between the
  # fingers (~4 kPa on an inner pad at 2.3 kPa/N, more where the contact is concentrated), while
  # a planner step changes a pressure by < 3 kPa in our runs: 8 kPa lies between the two.
  F1: {readjust_kpa: 20, safety_kpa: 5, change_kpa: 8}
  F2: {readjust_kpa: 20, safety_kpa: 5, change_kpa: 8}
  F3: {readjust_kpa: 30, safety_kpa: 20, change_kpa: 8}
  max_readjustments: 8
  torque_increment_nm: 0.02
  contact_floor_kpa: 1.0
hand:
  tactile_layout: pps
  grasp_torque_nm: 0.5  # the box's thresholds are the highest of the three experiments
  max_torque_nm: 5.0
grasp:
  hold_torque_nm: 0.8
tactile:
  layer_thickness_mm: 3
  layer_exponent: 0.5
path:
  # A translation with a 12 deg tilt about the palm's x (the box's long axis across the hand):
  # the cavity floor tilts past the ball's rolling-friction angle part-way along the path.
  translate_m: [0.0, -0.02, 0.0]
  rotate_deg: 12
  axis: [1, 0, 0]
  plan_step_mm: 1.0
  plan_step_deg: 1.0
  steps: 810  # 27 s at 30 Hz, the paper's change at t = 27-28 s
planner:
  reference: nominal
physics:
  # A lead ball in a box: the notes measured it sinking into walls at 240 Hz; 8 mm walls hold
  # (objects/data/box-lead-ball.yaml), so 240 Hz is kept for speed.
  rate_hz: 240
task:
  timeout_s: 90
