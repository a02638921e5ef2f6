# Learned by `fingerbench learn` (paper section 4) for object 'soda-can', scenario 'default', policy 'paper'.
# Seeds: 0 1; slip tolerance 2 mm; 50 trials (7 probes + 43 in 8 sets); safety converged.
fingers:
  F1: {readjust_kpa: 13.67, safety_kpa: 13.67, change_kpa: 15}
  F2: {readjust_kpa: 15.04, safety_kpa: 15.04, change_kpa: 15}
  F3: {readjust_kpa: 28.71, safety_kpa: 28.71, change_kpa: 20}
max_readjustments: 8
torque_increment_nm: 0.02
contact_floor_kpa: 1
