# Open-loop identification run: valve voltage steps and a ramp instead of a controller,
# joints 3 and 4 held at the intermediate pose (m_E = 134 kg).
name: open_loop_steps
mass_case: "134"
duration_s: 6
control_period_s: 0.0018
physics_timestep_s: 0.00045
seed: 1
controller:
  type: open_loop
  schedule:
    - {t_begin_s: 0.5, t_end_s: 1.0, u_v: 1.0}
    - {t_begin_s: 1.5, t_end_s: 2.0, u_v: -1.0}
    - {t_begin_s: 3.0, t_end_s: 5.0, u_begin_v: 0.0, u_end_v: -0.8}
trajectories:
  joint1: {constant: 0.225}
  joint3: {constant: 0.25}
  joint4: {constant: 2.817}
