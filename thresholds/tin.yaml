# Learned by `fingerbench learn` (paper section 4) for object 'tin', scenario 'default', policy 'paper'.
# Seeds: 0 1; slip tolerance 2 mm; 51 trials (7 probes + 44 in 9 sets); safety converged.
fingers:
  F1: {readjust_kpa: 8.54, safety_kpa: 8.54, change_kpa: 15}
  F2: {readjust_kpa: 15.38, safety_kpa: 15.38, change_kpa: 15}
  F3: {readjust_kpa: 23.93, safety_kpa: 23.93, change_kpa: 20}
max_readjustments: 8
torque_increment_nm: 0.02
contact_floor_kpa: 1
