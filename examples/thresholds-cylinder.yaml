# Thresholds of the paper's cylinder experiment (section 5): readjustment 10/10/20 kPa and
# safety 5/5/10 kPa for F1/F2/F3. The paper gives no change threshold for it; 15 kPa is our choice.
fingers:
  F1: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}
  F2: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}
  F3: {readjust_kpa: 20, safety_kpa: 10, change_kpa: 15}
max_readjustments: 10      # torque increments per finger per planner step
torque_increment_nm: 0.02  # raise of the finger's torque limit per increment
contact_floor_kpa: 1.0     # below it a finger is "not in contact" and is skipped
