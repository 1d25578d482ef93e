# Identification run for the piston model's friction: the doublet PRBS of
# excitation_prbs_134.yaml with bits of 100 ms instead of 40 ms, at m_E = 134 kg under
# the same slow position loop of 0.5 V/m. Each bit lasts long enough for the piston to
# reach steady sliding: in simulation of config/robot.yaml its speed reaches 163 mm/s
# (99th percentile; 8 x the Stribeck velocity) where the 40 ms bits reach 37 mm/s, and it
# stays within 190..248 mm of the 450 mm stroke. That is what pins the viscous friction
# against the Stribeck curve's shape (docs/identify.md, "What pins the viscous
# friction"); `identify` says in its report whether a log does. Safe on the rig:
# |u| <= 0.6 V + 0.5 V/m x excursion.
name: excitation_friction_134
mass_case: "134"
duration_s: 30
control_period_s: 0.0018
physics_timestep_s: 0.00045
seed: 1
controller:
  type: open_loop
  position_hold_gain_v_per_m: 0.5
  schedule:
    - {t_begin_s: 0.5, t_end_s: 30.0,
       prbs: {amplitude_v: 0.6, bit_period_s: 0.1, seed: 12, doublet: true}}
trajectories:
  joint1: {constant: 0.225}
  joint3: {constant: 0.25}
  joint4: {constant: 2.817}
