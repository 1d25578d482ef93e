# Identification run for the linear model (eq. 5): a doublet PRBS of +-0.6 V around
# mid-stroke at m_E = 134 kg, kept near the centre by a slow position loop of 0.5 V/m
# (stable while b0 k < a1 a2, Routh on eq. 4: by eq. 5 k < 1.09 V/m at 134 kg and
# 0.81 V/m at 180.5 kg; the log records the whole command, so `identify` fits from it).
# Bits of 40 ms excite 0.3..8 Hz; each bit is followed by its negative, so the piston
# returns after every pair; in simulation of config/robot.yaml it stays within 11 mm of
# mid-stroke (docs/identify.md). Safe on the rig: |u| <= 0.6 V + 0.5 V/m x excursion.
name: excitation_prbs_134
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
       prbs: {amplitude_v: 0.6, bit_period_s: 0.04, seed: 12, doublet: true}}
trajectories:
  joint1: {constant: 0.225}
  joint3: {constant: 0.25}
  joint4: {constant: 2.817}
