# Identification run for the dead zone and breakaway: a staircase of valve voltages on
# each side (0.1 V steps held 0.4 s, up to 0.5 V), centred between the two sides, at
# m_E = 134 kg, under a slow position loop of 4 V/m that pulls the piston back to
# mid-stroke between the staircases. The voltage at which the piston first moves on
# each side is the dead zone plus what breakaway friction needs.
name: excitation_steps_134
mass_case: "134"
duration_s: 10
control_period_s: 0.0018
physics_timestep_s: 0.00045
seed: 1
controller:
  type: open_loop
  position_hold_gain_v_per_m: 4.0
  schedule:
    - {t_begin_s: 0.5, t_end_s: 0.9, u_v: 0.1}
    - {t_begin_s: 0.9, t_end_s: 1.3, u_v: 0.2}
    - {t_begin_s: 1.3, t_end_s: 1.7, u_v: 0.3}
    - {t_begin_s: 1.7, t_end_s: 2.1, u_v: 0.4}
    - {t_begin_s: 2.1, t_end_s: 2.5, u_v: 0.5}
    - {t_begin_s: 5.5, t_end_s: 5.9, u_v: -0.1}
    - {t_begin_s: 5.9, t_end_s: 6.3, u_v: -0.2}
    - {t_begin_s: 6.3, t_end_s: 6.7, u_v: -0.3}
    - {t_begin_s: 6.7, t_end_s: 7.1, u_v: -0.4}
    - {t_begin_s: 7.1, t_end_s: 7.5, u_v: -0.5}
trajectories:
  joint1: {constant: 0.225}
  joint3: {constant: 0.25}
  joint4: {constant: 2.817}
