# The base experiment of the smoke sweep: 3 s at the 134 kg pose, one 70 mm move of
# joint 1 between two holds, so that every Table 3 figure is defined in a short run.
name: smoke_base
mass_case: "134"
duration_s: 3
control_period_s: 0.0018     # paper: dSPACE DS-1104 control cycle
physics_timestep_s: 0.00045  # 4 physics steps per control period
seed: 1
controller:
  type: ppva
  nominal_mass_kg: 134
  differentiator:
    acceleration_filter: {cutoff_hz: 25, order: butterworth2}
trajectories:
  joint1:
    segments:
      - {t_begin_s: 0.0, t_end_s: 0.5, hold: 0.13}
      - {t_begin_s: 0.5, t_end_s: 1.5, from: 0.13, to: 0.2}
      - {t_begin_s: 1.5, t_end_s: 3.0, hold: 0.2}
  joint3: {constant: 0.25}
  joint4: {constant: 2.817}
