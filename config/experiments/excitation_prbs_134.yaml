# Identification run for the linear model (eq. 5): a doublet PRBS of +-0.6 V around
# mid-stroke at m_E = 134 kg, kept near the centre by a slow position loop of 2 V/m
# (closed-loop pole near b0 k / a1 = 3.6 rad/s, below the pneumatic resonance
# sqrt(a1) = 5.4 rad/s; the log records the whole command, so `identify` fits from it).
# Bits of 40 ms excite 0.3..8 Hz; each bit is followed by its negative, so the piston
# returns after every pair and stays within about +-40 mm of mid-stroke (measured in
# simulation, docs/identify.md). Safe on the rig: |u| <= 0.6 + 2 V/m x excursion.
name: excitation_prbs_134
mass_case: "134"
duration_s: 30
control_period_s: 0.0018
physics_timestep_s: 0.00045
seed: 1
controller:
  type: open_loop
  position_hold_gain_v_per_m: 2.0
  schedule:
    - {t_begin_s: 0.5, t_end_s: 30.0,
       prbs: {amplitude_v: 0.6, bit_period_s: 0.04, seed: 12, doublet: true}}
trajectories:
  joint1: {constant: 0.225}
  joint3: {constant: 0.25}
  joint4: {constant: 2.817}
