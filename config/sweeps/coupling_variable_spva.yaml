# The timestep study's second part (docs/pneumatics.md, "Choosing the timestep"): the
# Table 3 run variable_spva with physics_coupling: position (the LuGre bristle follows
# the piston position the rigid step reached) at one, two and eight physics steps per
# 1.8 ms control period, 4 pneumatic sub-steps, over the ten sensor-noise seeds 1..10.
# scripts/timestep_study compares it with the reference of timestep_variable_spva.yaml
# (0.225 ms, 16 sub-steps, start-velocity coupling).
name: coupling_variable_spva
base: ../experiments/variable_spva.yaml
design: grid
parameters:
  - {path: physics_coupling, value: position}
  - {path: physics_timestep_s, values: [0.000225, 0.0009, 0.0018]}
  - {path: robot.pneumatics.substeps, value: 4}
  - {path: seed, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}
