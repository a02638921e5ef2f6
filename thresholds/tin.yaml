# Learned by `fingerbench learn` (paper section 4) for object 'tin', scenario 'default', policy 'paper'.
# Seeds: 0 1; slip tolerance 2 mm; 35 trials (7 probes + 28 in 7 sets); safety converged.
fingers:
  F1: {readjust_kpa: 13.68, safety_kpa: 10.94, change_kpa: 15}
  F2: {readjust_kpa: 29.05, safety_kpa: 23.24, change_kpa: 15}
  F3: {readjust_kpa: 46.14, safety_kpa: 36.91, change_kpa: 20}
max_readjustments: 8
torque_increment_nm: 0.02
contact_floor_kpa: 1
