# The timestep convergence study's check of its reference (docs/pneumatics.md,
# "Choosing the timestep"): the reference setting of config/sweeps/timestep_*.yaml
# (0.225 ms, 16 pneumatic sub-steps) against half its timestep, 0.1125 ms, on the
# 134 kg PPVA run over the same ten sensor-noise seeds.
name: timestep_reference_mass_134_ppva
base: ../experiments/mass_134_ppva.yaml
design: grid
parameters:
  - {path: physics_coupling, value: start_velocity}   # the study's first part
  - {path: physics_timestep_s, values: [0.0001125, 0.000225]}
  - {path: robot.pneumatics.substeps, value: 16}
  - {path: seed, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}
