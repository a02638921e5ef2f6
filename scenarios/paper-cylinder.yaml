# The paper's first experiment (section 5.1): a tin grasped with F1 and F2 opposite F3, lifted,
# then translated in the hand along a long path. Thresholds from the paper (F1/F2/F3).
name: paper-cylinder
description: Translation of a tin (cylinder); expected to stop on F3 weak contact before the end.
object: tin
policy: paper
thresholds:
  F1: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}
  F2: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}
  F3: {readjust_kpa: 20, safety_kpa: 10, change_kpa: 25}
  max_readjustments: 8
  torque_increment_nm: 0.02
  contact_floor_kpa: 1.0
hand:
  tactile_layout: pps
  grasp_torque_nm: 0.35
path:
  translate_m: [0.0, -0.03, 0.0]
  steps: 840
task:
  timeout_s: 90
