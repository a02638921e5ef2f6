# Learned by `fingerbench learn` (paper section 4) for object 'tin', scenario 'default', policy 'paper'.
# Seeds: 0 1; slip tolerance 2 mm; 51 trials (7 probes + 44 in 7 sets); safety converged.
fingers:
  F1: {readjust_kpa: 5.47, safety_kpa: 5.47, change_kpa: 15}
  F2: {readjust_kpa: 16.41, safety_kpa: 16.41, change_kpa: 15}
  F3: {readjust_kpa: 22.97, safety_kpa: 22.97, change_kpa: 20}
max_readjustments: 8
torque_increment_nm: 0.02
contact_floor_kpa: 1
