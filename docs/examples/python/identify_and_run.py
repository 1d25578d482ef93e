"""Identification of a log and a run on the identified profile: the PRBS excitation at
134 kg (config/experiments/excitation_prbs_134.yaml) run in simulation stands for a
rig's log; the piston model (valve, dead zone, friction, loop delay) is fitted to it,
its robot profile written to --out, and the 134 kg PPVA experiment run on that profile
beside the same experiment on the profile the log came from (config/robot.yaml).

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/python/identify_and_run.py --out renders/identified
"""

import argparse
import os

import pneumarm


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--log-experiment", default="config/experiments/excitation_prbs_134.yaml")
    parser.add_argument("--experiment", default="config/experiments/mass_134_ppva.yaml")
    parser.add_argument("--out", default="renders/identified", help="folder for the profile")
    parser.add_argument("--log-duration", type=float, help="the log's length [s] (default 30)")
    parser.add_argument("--duration", type=float, help="the run's length [s] (default 60)")
    args = parser.parse_args()

    excitation = pneumarm.load_experiment(args.log_experiment)
    if args.log_duration:
        excitation.duration_s = args.log_duration
    log = pneumarm.run(excitation)
    fit = pneumarm.identify(log, model="piston")
    for name, estimate in fit["report"]["estimates"].items():
        print("%-28s %12.5g %s" % (name, estimate["value"], estimate["unit"]))

    os.makedirs(args.out, exist_ok=True)
    profile = os.path.join(args.out, "robot_identified.yaml")
    with open(profile, "w") as f:
        f.write(fit["profile"])

    experiment = pneumarm.load_experiment(args.experiment)
    if args.duration:
        experiment.duration_s = args.duration
    for name, e in (("config/robot.yaml", experiment), (profile, experiment.with_robot(profile))):
        m = pneumarm.run(e).metrics
        print("%-40s tracking max %6.2f mm, steady state max %6.3f mm" % (
            name, m["tracking_max_mm"], m["steady_state_max_mm"]))


if __name__ == "__main__":
    main()
