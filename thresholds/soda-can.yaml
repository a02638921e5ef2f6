# Learned by `fingerbench learn` (paper section 4) for object 'soda-can', scenario 'default', policy 'paper'.
# Seeds: 0 1; slip tolerance 2 mm; 42 trials (7 probes + 35 in 7 sets); safety converged.
fingers:
  F1: {readjust_kpa: 23.38, safety_kpa: 20.78, change_kpa: 15}
  F2: {readjust_kpa: 27.07, safety_kpa: 24.06, change_kpa: 15}
  F3: {readjust_kpa: 51.68, safety_kpa: 45.94, change_kpa: 20}
max_readjustments: 8
torque_increment_nm: 0.02
contact_floor_kpa: 1
