# The laws of docs/controllers.md on the sampled rigs of the variable-mass study on the
# calibrated rig profile (config/sweeps/rig_variable_ppva_uncertainty_lhs.yaml: the PPVA's
# mass estimate scale, the valve's dead zone and its estimate, the Coulomb friction and
# the noise seed sampled by a Latin hypercube), every law with the settings of its shipped
# config/experiments/variable_<law>.yaml. `pneumarm compare` runs each law on the same
# rigs and compares them case by case (docs/controllers.md, "Comparison under uncertainty").
name: rig_variable_uncertainty
rigs: ../sweeps/rig_variable_ppva_uncertainty_lhs.yaml
cases: 200
trace_case: 0
controllers:
  - {type: spva}
  - {type: ppva}
  - {type: pva_ff, pva_ff: {gains: scheduled}}
  - {type: sliding_mode, sliding_mode: {settling_time_s: 1.4, reaching_pole_ratio: 10, switching_gain_v: 1.0}}
  - {type: pid, pid: {design_mass_kg: 180.5, natural_frequency_rad_s: 12, integral_zero_ratio: 0.1, integral_limit_v: 2}}
  # the rig profile's Coulomb friction F_c (config/robot_rig.yaml, held at config/robot.yaml's
  # 25 N; the sampled F_c spans 15-40 N around it, as on the nominal profile)
  - {type: cascade, cascade: {coulomb_friction_n: 25}}
