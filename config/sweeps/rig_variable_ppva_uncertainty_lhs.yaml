# The variable-mass study of variable_ppva_uncertainty_lhs.yaml on the calibrated rig profile
# (config/robot_rig.yaml: k_q 0.346 of the design model's, a 1.8 ms loop delay, F_c 25 N and
# F_s 40 N held at config/robot.yaml's), on the same 1000 sampled rigs (the same parameters,
# values, ranges, case count and sampling seed; the sampled dead zone, on both sides of the
# valve, replaces the profile's fitted 5.19 %). The friction column samples the Coulomb
# friction F_c over 15-40 N, as on the nominal profile, below the profile's F_s of 40 N.
# (The former fit, F_c = F_s = 10 N, had this column sample F_s instead.)
# The PPVA half of a pair with
# rig_variable_spva_uncertainty_lhs.yaml (docs/robustness.md).
name: rig_variable_ppva_uncertainty_lhs
base: rig_variable_ppva_base.yaml
design: latin_hypercube
cases: 1000
seed: 13
parameters:
  - {path: controller.mass_estimate_scale, range: [0.5, 1.5]}
  - {path: robot.pneumatics.valve.dead_zone_fraction, range: [0.03, 0.07]}
  - {path: controller.dead_zone.estimate_v, range: [0.15, 0.35]}
  - {path: robot.pneumatics.friction.coulomb_n, range: [15, 40]}
  - {path: seed, range: [1, 1000], integer: true}
