# Not in the paper: the variable-mass case with the PPVA scheduled on MuJoCo's own
# equivalent mass (M[0,0] / R_p^2) instead of the Steiner law, to show what the
# Steiner approximation costs.
name: variable_ppva_mujoco
mass_case: "variable"
duration_s: 60
control_period_s: 0.0018
physics_timestep_s: 0.0018   # as variable_ppva.yaml
physics_coupling: position
seed: 1
controller:
  type: ppva_mujoco
  nominal_mass_kg: 134
  differentiator:
    acceleration_filter: {cutoff_hz: 25, order: butterworth2}
trajectories:
  joint1: table2
  joint3: table2
  joint4: table2
