# The paper's second experiment (section 5.2): a plastic ball translated in a three-finger grasp.
name: paper-sphere
description: Translation of a plastic ball (sphere); expected to complete with F3 readjustments.
object: plastic-ball
policy: paper
thresholds:
  F1: {readjust_kpa: 15, safety_kpa: 10, change_kpa: 20}
  F2: {readjust_kpa: 15, safety_kpa: 10, change_kpa: 20}
  F3: {readjust_kpa: 30, safety_kpa: 20, change_kpa: 30}
  max_readjustments: 8
  torque_increment_nm: 0.02
  contact_floor_kpa: 1.0
hand:
  tactile_layout: pps
  grasp_torque_nm: 0.4
path:
  translate_m: [0.0, -0.02, 0.0]
  steps: 660
task:
  timeout_s: 90
