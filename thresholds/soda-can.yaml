# Learned by `fingerbench learn` (paper section 4) for object 'soda-can', scenario 'default', policy 'paper'.
# Seeds: 0 1; slip tolerance 2 mm; 18 trials (7 probes + 11 in 4 sets); safety converged.
fingers:
  F1: {readjust_kpa: 16.41, safety_kpa: 10.94, change_kpa: 15}
  F2: {readjust_kpa: 18.04, safety_kpa: 12.03, change_kpa: 15}
  F3: {readjust_kpa: 34.46, safety_kpa: 22.97, change_kpa: 20}
max_readjustments: 8
torque_increment_nm: 0.02
contact_floor_kpa: 1
