"""Your own controller in the loop: the paper's SPVA with a velocity feed-forward,
written in Python around the library's own PVA, against the SPVA alone, on the
86.5 kg case (config/experiments/mass_86_5_spva.yaml). Prints both runs' Table 3
figures and draws the tracking error of each (a PNG, matplotlib's Agg backend).

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/python/own_controller.py --out renders/own_controller.png
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import pneumarm  # noqa: E402


class FeedForwardPva:
    """u = SPVA(sample) + (a1 / b0) dy_d: in eq. 4's model a constant command u moves the
    piston at the steady velocity (b0 / a1) u, so a1 / b0 [V s/m] is the command that
    carries the reference's velocity without waiting for an error. By eq. 5,
    a1 / b0 = 2 A P0 / (R T k_q), the same at every mass."""

    def __init__(self, experiment):
        self.pva = pneumarm.PvaController.from_experiment(experiment)
        model = pneumarm.gains(self.pva.nominal_mass_kg)
        self.feed_forward_v_s_per_m = model["a1"] / model["b0"]

    def reset(self, cycle):
        self.cycle = cycle
        self.pva.reset(cycle)

    def __call__(self, sample):
        _, dy_d, _ = self.cycle.reference(sample.t_s)
        return self.pva(sample) + self.feed_forward_v_s_per_m * dy_d

    def last_gains(self):
        return self.pva.last_gains()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiment", default="config/experiments/mass_86_5_spva.yaml")
    parser.add_argument("--out", default="renders/own_controller.png", help="the figure (PNG)")
    parser.add_argument("--duration", type=float, help="run length [s] (default: the file's)")
    args = parser.parse_args()

    experiment = pneumarm.load_experiment(args.experiment)
    if args.duration:
        experiment.duration_s = args.duration  # checked as the file's value would be
    runs = {
        "SPVA": pneumarm.run(experiment),
        "SPVA + velocity feed-forward": pneumarm.run(experiment, FeedForwardPva(experiment)),
    }
    print("%-30s %12s %12s %14s %14s" % ("controller", "tracking max", "tracking avg",
                                         "steady max", "chattering"))
    for name, run in runs.items():
        m = run.metrics
        print("%-30s %9.2f mm %9.2f mm %11.3f mm %10.1f V/s" % (
            name, m["tracking_max_mm"], m["tracking_avg_mm"], m["steady_state_max_mm"],
            m["chattering_v_per_s"]))

    figure, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 5))
    for name, run in runs.items():
        axes[0].plot(run.log["t"], 1e3 * run.log["e"], label=name, linewidth=0.7)
        axes[1].plot(run.log["t"], run.log["u"], label=name, linewidth=0.5)
    axes[0].set_ylabel("error y_d - y [mm]")
    axes[1].set_ylabel("valve command u [V]")
    axes[1].set_xlabel("t [s]")
    axes[0].legend()
    axes[0].set_title("%s: your controller against SPVA" % experiment.name)
    figure.tight_layout()
    figure.savefig(args.out, dpi=100)
    print("figure:", args.out)


if __name__ == "__main__":
    main()
