# A robustness study of the PPVA at the heaviest case of Table 3 (180.5 kg): 1000 runs
# of 60 s, a seeded Latin hypercube over the parameters the controller does not know
# exactly. The ranges are assumptions: the mass estimate +-50 % (the frozen-time study's
# span), the true dead zone 3-7 % of the stroke around the paper's "about 5 %" (5.3),
# the driver's dead-zone estimate 0.15-0.35 V around 0.25 V, Coulomb friction 15-40 N
# around the 25 N assumption of config/robot.yaml, and the sensor-noise seed.
name: ppva_uncertainty_lhs
base: ../experiments/mass_180_5_ppva.yaml
design: latin_hypercube
cases: 1000
seed: 13
parameters:
  - {path: controller.mass_estimate_scale, range: [0.5, 1.5]}
  - {path: robot.pneumatics.valve.dead_zone_fraction, range: [0.03, 0.07]}
  - {path: controller.dead_zone.estimate_v, range: [0.15, 0.35]}
  - {path: robot.pneumatics.friction.coulomb_n, range: [15, 40]}
  - {path: seed, range: [1, 1000], integer: true}
