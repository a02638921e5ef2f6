# The paper's third experiment (section 5.3): a wooden box with a lead ball inside; the
# translation eventually makes the ball roll to the other side (centre of mass moves).
name: paper-box
description: Translation of a box with a loose lead ball; expected to stop on a pressure change.
object: box-lead-ball
policy: paper
thresholds:
  F1: {readjust_kpa: 20, safety_kpa: 5, change_kpa: 8}
  F2: {readjust_kpa: 20, safety_kpa: 5, change_kpa: 8}
  F3: {readjust_kpa: 30, safety_kpa: 20, change_kpa: 8}
  max_readjustments: 8
  torque_increment_nm: 0.02
  contact_floor_kpa: 1.0
hand:
  tactile_layout: pps
  grasp_torque_nm: 0.5
path:
  translate_m: [0.0, -0.02, 0.0]
  rotate_deg: 12
  axis: [1, 0, 0]
  steps: 810
task:
  timeout_s: 90
