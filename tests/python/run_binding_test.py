"""pneumarm.run over the one loop: the same log and metrics as `pneumarm run`, the log
as a read-only numpy structured array with log.csv's columns, a stop signal as
KeyboardInterrupt, bad input as InputError with the command line's message."""

import json
import signal
import subprocess

import numpy as np
import pytest

import pneumarm
from conftest import CLI, EXPERIMENTS


def cli_run(experiment, out):
    subprocess.run([str(CLI), "run", str(experiment), "--out", str(out)], check=True,
                   capture_output=True)
    with open(out / "log.csv") as f:
        header = f.readline().strip().split(",")
    values = np.loadtxt(out / "log.csv", delimiter=",", skiprows=1)
    return header, values, json.loads((out / "metrics.json").read_text())


def test_a_run_gives_the_command_lines_log_and_metrics_exactly(tmp):
    experiment = EXPERIMENTS / "mass_134_spva.yaml"
    header, values, metrics = cli_run(experiment, tmp / "cli")
    run = pneumarm.run(pneumarm.load_experiment(str(experiment)))
    assert list(run.log.dtype.names) == header == pneumarm.log_columns()
    assert len(run.log) == len(values) == 33334  # 60 s at 1.8 ms, both ends
    for column in ("t", "y", "u", "p1", "p2"):
        np.testing.assert_array_equal(run.log[column], values[:, header.index(column)], column)
    # every column (NaN where the plant has no truth) and every figure
    for j, column in enumerate(header):
        np.testing.assert_array_equal(run.log[column], values[:, j], column)
    assert run.metrics == metrics


def test_the_log_is_a_read_only_view_that_keeps_its_run_alive():
    run = pneumarm.run(EXPERIMENTS / "mass_86_5_spva.yaml")
    log = run.log
    del run
    assert not log.flags.writeable
    with pytest.raises(ValueError):
        log["u"][0] = 1.0
    assert log["t"][1] == pytest.approx(0.0018)
    # the tracking error column is y_d - y, as the control cycle logged it
    np.testing.assert_array_equal(log["e"], log["y_d"] - log["y"])


def test_run_saves_the_command_lines_folder(tmp):
    run = pneumarm.run(EXPERIMENTS / "mass_134_spva.yaml")
    run.save(tmp / "py")
    _, values, metrics = cli_run(EXPERIMENTS / "mass_134_spva.yaml", tmp / "cli")
    assert (tmp / "py" / "log.csv").read_text() == (tmp / "cli" / "log.csv").read_text()
    assert json.loads((tmp / "py" / "metrics.json").read_text()) == metrics


class InterruptAt:
    """Sends itself SIGINT at period `k`, as Ctrl-C would, and then holds 0 V."""

    def __init__(self, k):
        self.k = k

    def reset(self, cycle):
        self.calls = 0

    def __call__(self, sample):
        self.calls += 1
        if self.calls == self.k:
            signal.raise_signal(signal.SIGINT)
        return 0.0


def test_a_stop_signal_ends_the_run_with_keyboard_interrupt_and_restores_pythons_handler():
    controller = InterruptAt(100)
    with pytest.raises(KeyboardInterrupt):
        pneumarm.run(EXPERIMENTS / "mass_134_spva.yaml", controller)
    # the loop stopped at the next period, not at the end of the 60 s
    assert controller.calls == 100
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_bad_input_is_an_input_error_with_the_command_lines_message(tmp):
    bad = tmp / "bad.yaml"
    bad.write_text((EXPERIMENTS / "mass_134_spva.yaml").read_text().replace(
        "duration_s: 60", "duration_s: -5"))
    cli = subprocess.run([str(CLI), "run", str(bad), "--out", str(tmp / "out")],
                         capture_output=True, text=True)
    assert cli.returncode == 2
    with pytest.raises(pneumarm.InputError) as error:
        pneumarm.load_experiment(str(bad))
    assert isinstance(error.value, ValueError)
    assert cli.stderr == "pneumarm: error: " + str(error.value) + "\n"
    assert "duration_s" in str(error.value)
    with pytest.raises(pneumarm.InputError, match="no_such.yaml"):
        pneumarm.load_experiment(str(tmp / "no_such.yaml"))
