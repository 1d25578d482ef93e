# The paper's headline claim under uncertainty: the variable-mass experiment (joints 3 and
# 4 on Table 2, m_E between 86.5 and 180.5 kg) with the PPVA on the same 1000 sampled rigs as
# ppva_uncertainty_lhs.yaml and variable_spva_uncertainty_lhs.yaml (the same parameters,
# ranges, case count and sampling seed give the same Latin hypercube), so that
# `pneumarm sweep analyze` compares the two controllers case by case
# (docs/robustness.md). The ranges are the assumptions documented there.
name: variable_ppva_uncertainty_lhs
base: ../experiments/variable_ppva.yaml
design: latin_hypercube
cases: 1000
seed: 13
parameters:
  - {path: controller.mass_estimate_scale, range: [0.5, 1.5]}
  - {path: robot.pneumatics.valve.dead_zone_fraction, range: [0.03, 0.07]}
  - {path: controller.dead_zone.estimate_v, range: [0.15, 0.35]}
  - {path: robot.pneumatics.friction.coulomb_n, range: [15, 40]}
  - {path: seed, range: [1, 1000], integer: true}
