"""A parameter study in ten lines: the smoke sweep (config/sweeps/smoke.yaml: both
controllers x two true valve dead zones x two dead-zone estimates of the driver, 3 s
each) on two threads, and the steady-state error of each case.

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/python/parameter_study.py
"""

import pneumarm

results = pneumarm.sweep("config/sweeps/smoke.yaml", jobs=2)
print("controller  dead zone [-]  driver's estimate  steady-state max")
for i in range(len(results["index"])):
    print("%-10s  %13.2f  %15.2f V  %13.3f mm" % (
        results["controller.type"][i],
        results["robot.pneumatics.valve.dead_zone_fraction"][i],
        results["controller.dead_zone.estimate_v"][i],
        results["steady_state_max_mm"][i]))
