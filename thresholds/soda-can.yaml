# Learned by `fingerbench learn` (paper section 4) for object 'soda-can', scenario 'default', policy 'paper'.
# Seeds: 0 1; slip tolerance 2 mm; 33 trials (7 probes + 26 in 5 sets); safety converged.
fingers:
  F1: {readjust_kpa: 9.85, safety_kpa: 7.88, change_kpa: 15}
  F2: {readjust_kpa: 13.13, safety_kpa: 10.5, change_kpa: 15}
  F3: {readjust_kpa: 22.98, safety_kpa: 18.38, change_kpa: 20}
max_readjustments: 8
torque_increment_nm: 0.02
contact_floor_kpa: 1
