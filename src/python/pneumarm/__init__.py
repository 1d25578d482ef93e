"""pneumarm from Python: the same library as the ``pneumarm`` command line.

Experiments are loaded and validated by the library's reader, run in the one control
loop (with their own controller or one written in Python), and their logs come back as
numpy structured arrays with the columns of log.csv::

    import pneumarm
    e = pneumarm.load_experiment("config/experiments/mass_134_spva.yaml")
    run = pneumarm.run(e)
    run.log["y"], run.metrics["tracking_max_mm"]

A controller is any object with ``reset(cycle)`` and ``__call__(sample) -> volts``
(optionally ``last_gains() -> (kp, kv, ka)`` for the log's gain columns); see
docs/python.md.
"""

import json
import os
import sys
import tempfile

try:
    import numpy  # noqa: F401  (the logs are numpy arrays)
except ImportError as error:  # another interpreter than the one the package is built for
    raise ImportError(
        "pneumarm needs numpy, which %s cannot import: use the interpreter the package is "
        "built for, Debian's /usr/bin/python3 with python3-numpy (scripts/setup installs "
        "it; docs/python.md)" % sys.executable) from error

from ._pneumarm import (  # noqa: F401  (the public names)
    ControllerInput,
    Cycle,
    Experiment,
    InputError,
    PvaController,
    Sample,
    gains,
    inertia,
    load_experiment,
    log_columns,
)
from . import _pneumarm

__all__ = [
    "ControllerInput", "Cycle", "Experiment", "InputError", "PvaController", "Run", "Sample",
    "compare", "gains", "identify", "inertia", "load_experiment", "log_columns", "reproduce",
    "run", "sweep",
]


class Run:
    """One run: ``log`` (numpy structured array, one row per control period, the columns
    of log.csv: t, y_d, y, e, u, p1, p2, ...; read-only), ``metrics`` (a dict, as
    metrics.json) and ``experiment``. ``save(folder)`` writes log.csv and metrics.json as
    ``pneumarm run --out folder`` does."""

    def __init__(self, result):
        self._result = result
        self.log = result.log
        self.metrics = json.loads(result.metrics_json)
        self.experiment = result.experiment

    def save(self, out):
        """Writes out/log.csv and out/metrics.json (the folder: new, empty, or an earlier
        pneumarm output folder, replaced when complete)."""
        self._result.save(os.fspath(out))

    def __repr__(self):
        return "<pneumarm.Run %s: %d rows>" % (self.experiment.name, len(self.log))


def run(experiment, controller=None):
    """Runs ``experiment`` (an Experiment, or the path of its file) in simulation through
    the one loop, with its own controller, or with ``controller``: an object with
    ``reset(cycle)`` and ``__call__(sample) -> volts``, called once per control period.
    Returns a Run. The GIL is released while the library runs; Ctrl-C stops the run with
    KeyboardInterrupt; what the controller raises is raised here."""
    if not isinstance(experiment, Experiment):
        experiment = load_experiment(os.fspath(experiment))
    return Run(_pneumarm.run_experiment(experiment, controller))


def reproduce(experiments=None, jobs=0, out=None, robot=None, video=False,
              seeds=_pneumarm.DEFAULT_REPRODUCTION_SEEDS):
    """The paper's eight Table 3 runs and the PPVA on MuJoCo's inertia, in parallel on
    ``jobs`` threads (0: one per core), as ``pneumarm reproduce``: a dict with "report"
    (Table 3 beside the paper's, as printed), "table3" (as table3.json), "runs" (a Run per
    experiment name) and "wall_time_s"; with ``out``, the command's folder is written too.
    ``robot`` (a robot profile's path, as ``--robot``) also runs them on that profile:
    "rig" (the same four entries for those runs; with ``out``, written to out/rig) and
    "comparison" (out/profiles.txt: both profiles beside the paper). ``video=True`` (as
    ``--video``, needs ``out``) renders out/variable_ppva.mp4. ``seeds`` (as ``--seeds``,
    the same default) runs the eight at that many noise seeds: the report gives each
    figure's mean and standard deviation over them."""
    r = _pneumarm.reproduce(
        None if experiments is None else os.fspath(experiments), jobs,
        None if out is None else os.fspath(out), None if robot is None else os.fspath(robot),
        video, seeds)
    r["runs"] = {name: Run(result) for name, result in r["runs"].items()}
    if "rig" in r:
        r["rig"]["runs"] = {name: Run(result) for name, result in r["rig"]["runs"].items()}
    return r


def sweep(path, jobs=0):
    """Every case of a sweep file (config/sweeps/*.yaml) on ``jobs`` threads (0: one per
    core), as ``pneumarm sweep``: results.csv's columns as a dict of numpy arrays (index,
    the parameter paths, the metrics (NaN where undefined or failed), error)."""
    return _pneumarm.sweep(os.fspath(path), jobs)


def compare(comparison, out, jobs=0, shard=None, shards=(), slurm=False, array=0,
            program=None):
    """Every controller of a comparison file (config/comparisons/*.yaml) on the same
    sampled rigs, as ``pneumarm compare`` (the same library call): the command's folder
    ``out`` and a dict with "markdown" (comparison.md's tables) and "summary" (the
    command's last line). ``shard`` ("K/N") runs one slice, ``shards`` (folders) gathers
    slices; ``slurm=True`` submits one job array per law (``array`` tasks each) and waits,
    its tasks running ``program``, the pneumarm command (required: this process is
    Python)."""
    return _pneumarm.compare(
        os.fspath(comparison), os.fspath(out), jobs, shard, [os.fspath(d) for d in shards],
        slurm, array, None if program is None else os.fspath(program))


def identify(log, model="linear", robot=None, mass_kg=None, segment_s=1.0,
             validation_fraction=0.25, validate=None, time_tolerance=None, optional=(),
             friction_from=None):
    """The plant's model from a log (a log.csv path or a Run), as ``pneumarm identify``:
    model "linear" (eq. 4 by output error), "piston" (the nonlinear piston model: valve,
    dead zone, friction, loop delay; needs p1, p2) or "both". Returns a dict with
    "report" (the command's --json), "text" (as printed) and "profile" (the robot profile
    fragment, or with the piston model a whole profile, as --robot-out writes it).
    validate, time_tolerance, optional and friction_from are the command's --validate
    (another log.csv path), --time-tolerance, --optional (names) and --friction-from
    (None: the command's default)."""
    args = (model, None if robot is None else os.fspath(robot), mass_kg or 0.0, segment_s,
            validation_fraction, None if validate is None else os.fspath(validate),
            time_tolerance, list(optional), friction_from)
    if isinstance(log, Run):
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, log.experiment.name)
            log.save(out)
            return _pneumarm.identify(os.path.join(out, "log.csv"), *args)
    return _pneumarm.identify(os.fspath(log), *args)
