# The timestep convergence study (docs/pneumatics.md, "Choosing the timestep") on the
# Table 3 run mass_180_5_spva: the physics timestep from 1/8 to 1 control period, 4 or 16
# pneumatic sub-steps per physics step, each setting over the ten sensor-noise seeds
# 1..10. The finest setting (0.225 ms, 16 sub-steps) is the reference; the seeds give
# the run-to-run spread a coarser setting must stay within.
name: timestep_mass_180_5_spva
base: ../experiments/mass_180_5_spva.yaml
design: grid
parameters:
  - {path: physics_coupling, value: start_velocity}   # the study's first part
  - {path: physics_timestep_s, values: [0.000225, 0.00045, 0.0006, 0.0009, 0.0018]}
  - {path: robot.pneumatics.substeps, values: [4, 16]}
  - {path: seed, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}
