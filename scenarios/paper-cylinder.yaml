# The paper's first experiment (section 5.1): a tin grasped with F1 and F2 opposite F3, lifted,
# then translated in the hand along a long path. Thresholds from the paper (F1/F2/F3).
# Schema: scenarios/README.md. Every value below that is not the paper's is our choice; why is
# said next to it.
name: paper-cylinder
description: Translation of a tin (cylinder); expected to stop on F3 weak contact before the end.
object: tin
policy: paper
thresholds:
  # Readjustment and safety: the paper's. Change thresholds are not in the paper: a rigid tin has
  # no moving mass, so they only need to stay above the jumps that a planner step plus a burst of
  # readjustments causes (up to ~10 kPa on F1/F2, ~20 kPa on F3 in our runs), 1.5x that.
  F1: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}
  F2: {readjust_kpa: 10, safety_kpa: 5, change_kpa: 15}
  F3: {readjust_kpa: 20, safety_kpa: 10, change_kpa: 30}
  # The paper gives no number; 8 increments of 0.02 N*m per planner step lets one step recover
  # ~0.16 N*m of squeeze, a few kPa, so a finger whose contact is leaving its pad cannot be held.
  max_readjustments: 8
  torque_increment_nm: 0.02
  contact_floor_kpa: 1.0
hand:
  tactile_layout: pps
  # Closing torque: gives 7-12 / 10-12 / 21 kPa on F1/F2/F3 after the lift, the paper's order
  # (12 / 6 / 39 kPa: F3 alone opposes F1 + F2, so it carries twice the force).
  grasp_torque_nm: 0.35
tactile:
  # The PPS pads' compliant cover (not published, estimate): 3 mm, with a Hertz-like profile
  # (p ~ sqrt(compression), exponent 0.5, the elliptical line-contact profile of an elastic layer).
  # With it the paper's safety thresholds are the equilibrium forces, as section 4 defines them:
  # ~2.3 kPa/N on an inner pad, so 5 kPa on F1 and F2 (2.2 N each) and 10 kPa on F3 (4.3 N) give
  # sum(mu N) = 0.5 * 8.7 N = m g of the 0.44 kg tin. With 1 mm (4.3 kPa/N) the tin slid out while
  # F1/F2 were held at 10 kPa.
  layer_thickness_mm: 3
  layer_exponent: 0.5
path:
  # 30 mm across the hand towards F1/F2 (palm -y): F3 follows and its contact moves towards its
  # fingertip. The planner stops where F3's contact leaves its fingertip (step 15, ~15 mm;
  # recorded in params.plan when the task gets that far: a trial plans only what it reaches).
  translate_m: [0.0, -0.03, 0.0]
  # Planned at 1 mm resolution, executed as ramps over 840 frames (28 s at 30 Hz, the paper's
  # t = 18-46 s), so a frame moves the object 0.036 mm.
  plan_step_mm: 1.0
  steps: 840
planner:
  # The idealised geometric planner: it believes the tin is where the grasp was planned.
  reference: nominal
task:
  timeout_s: 90
