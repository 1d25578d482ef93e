# The variable-mass experiment with the SPVA (config/experiments/variable_spva.yaml, the same
# keys and values) on the calibrated rig profile instead of the nominal one: the base of
# rig_variable_spva_uncertainty_lhs.yaml. `pneumarm run` on this file is
# `pneumarm run config/experiments/variable_spva.yaml --robot config/robot_rig.yaml`.
robot: ../robot_rig.yaml
name: rig_variable_spva
mass_case: "variable"
duration_s: 60
control_period_s: 0.0018     # paper: dSPACE DS-1104 control cycle
physics_timestep_s: 0.0018   # 1 physics step per control period, with the coupling below: within
physics_coupling: position   # the seed spread of the 0.225 ms reference, the bristle following
                             # the piston (docs/pneumatics.md, "Choosing the timestep")
seed: 1
controller:
  type: spva
  nominal_mass_kg: 134       # SPVA design mass (DESIGN.md: the intermediate case)
  differentiator:
    # the second difference of a 5 um position signal at 1.8 ms is +-1.5 m/s^2 of
    # noise; a 25 Hz 2nd-order low-pass (5x the 4.6 Hz third pole) keeps it out of u
    acceleration_filter: {cutoff_hz: 25, order: butterworth2}
trajectories:
  joint1: table2
  joint3: table2
  joint4: table2
