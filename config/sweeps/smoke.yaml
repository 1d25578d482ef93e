# The smoke sweep: 8 cases of 3 s (seconds in all), the one the tests use. Both
# controllers, two true valve dead zones, two dead-zone estimates of the valve driver.
name: smoke
base: smoke_base.yaml
design: grid
parameters:
  - {path: controller.type, values: [spva, ppva]}
  - {path: robot.pneumatics.valve.dead_zone_fraction, values: [0.04, 0.06]}
  - {path: controller.dead_zone.estimate_v, values: [0.2, 0.25]}
  - {path: seed, value: 3}
