# The paper's experiment: joint 1 on Table 2, joints 3 and 4 on Table 2 too (variable equivalent mass),
# controller cascade (control/controller_registry.hpp, docs/controllers.md).
name: variable_cascade
mass_case: "variable"
duration_s: 60
control_period_s: 0.0018     # paper: dSPACE DS-1104 control cycle
physics_timestep_s: 0.0018   # 1 physics step per control period, with the coupling below: within
physics_coupling: position   # the seed spread of the 0.225 ms reference, the bristle following
                             # the piston (docs/pneumatics.md, "Choosing the timestep")
seed: 1
controller:
  type: cascade
  nominal_mass_kg: 134       # the mass before the first valid Steiner mass
  # the nominal profile's Coulomb friction F_c (config/robot.yaml), compensated along the
  # position loop's reference velocity (control/cascade_controller.hpp)
  cascade: {coulomb_friction_n: 25}
  differentiator:
    # the second difference of a 5 um position signal at 1.8 ms is +-1.5 m/s^2 of
    # noise; a 25 Hz 2nd-order low-pass (5x the 4.6 Hz third pole) keeps it out of u
    acceleration_filter: {cutoff_hz: 25, order: butterworth2}
trajectories:
  joint1: table2
  joint3: table2
  joint4: table2
