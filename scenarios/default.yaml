# The base of `fingerbench run --object NAME` and of the default sweep: the planner's default
# grasp and path for the object, moderate thresholds.
name: default
description: Planner's default grasp and translation for any catalogue object.
object: tin
policy: paper
thresholds:
  F1: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}
  F2: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}
  F3: {readjust_kpa: 15, safety_kpa: 8, change_kpa: 20}
  max_readjustments: 8
  torque_increment_nm: 0.02
  contact_floor_kpa: 1.0
hand:
  grasp_torque_nm: 0.35
tactile:
  # The pads' compliant cover, as in the paper scenarios (estimate).
  layer_thickness_mm: 3
  layer_exponent: 0.5
path:
  # The planner's default path for the object, executed over 20 s (at one 1 mm waypoint per
  # frame, 30 mm/s, every policy dropped the tin within two waypoints).
  steps: 600
task:
  timeout_s: 60
