# The paper's second experiment (section 5.2): a plastic ball translated in a three-finger grasp.
# Schema: scenarios/README.md. Shared choices (hold, compliant layer, planner) as in
# paper-cylinder.yaml, for the same reasons.
name: paper-sphere
description: Translation of a plastic ball (sphere); expected to complete with F3 readjustments.
object: plastic-ball
policy: paper
thresholds:
  # Readjustment and safety: the paper's. Change thresholds (not in the paper): a rigid ball, so
  # only above the jumps of a planner step plus readjustments (1.5x, as for the tin).
  F1: {readjust_kpa: 15, safety_kpa: 10, change_kpa: 20}
  F2: {readjust_kpa: 15, safety_kpa: 10, change_kpa: 20}
  F3: {readjust_kpa: 30, safety_kpa: 20, change_kpa: 30}
  max_readjustments: 8
  torque_increment_nm: 0.02
  contact_floor_kpa: 1.0
hand:
  tactile_layout: pps
  grasp_torque_nm: 0.4  # higher thresholds than the tin's: the paper squeezes harder
  max_torque_nm: 5.0
grasp:
  hold_torque_nm: 0.8
tactile:
  layer_thickness_mm: 3
  layer_exponent: 0.5
path:
  translate_m: [0.0, -0.02, 0.0]
  plan_step_mm: 1.0
  steps: 660  # 22 s at 30 Hz, the paper's t = 28-50 s of planner steps
planner:
  reference: nominal
task:
  timeout_s: 90
