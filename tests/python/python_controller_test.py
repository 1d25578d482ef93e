"""A controller written in Python in the one loop: called once per control period with
a read-only view of the loop's Sample; one that delegates to the library's
PvaController gives the C++ run's log bit for bit; what it raises stops the run and is
raised by pneumarm.run."""

import numpy as np
import pytest

import pneumarm
from conftest import EXPERIMENTS


class Delegating:
    """A Python controller that wraps the experiment's own PVA and reports its gains."""

    def __init__(self, experiment):
        self.pva = pneumarm.PvaController.from_experiment(experiment)
        self.resets = 0
        self.calls = 0

    def reset(self, cycle):
        self.resets += 1
        self.pva.reset(cycle)

    def __call__(self, sample):
        self.calls += 1
        return self.pva(sample)

    def last_gains(self):
        return self.pva.last_gains()


@pytest.mark.parametrize("name", ["mass_134_spva", "variable_ppva", "variable_ppva_mujoco"])
def test_a_python_controller_delegating_to_the_pva_gives_the_cpp_log_bit_for_bit(name):
    experiment = pneumarm.load_experiment(str(EXPERIMENTS / (name + ".yaml")))
    cpp = pneumarm.run(experiment)
    controller = Delegating(experiment)
    python = pneumarm.run(experiment, controller)
    assert controller.resets == 1
    assert controller.calls == len(cpp.log) == len(python.log)
    # byte for byte: every column of every row, NaNs included
    assert python.log.tobytes() == cpp.log.tobytes()
    assert python.metrics == cpp.metrics


def test_the_pva_is_itself_a_controller():
    experiment = pneumarm.load_experiment(str(EXPERIMENTS / "mass_86_5_spva.yaml"))
    cpp = pneumarm.run(experiment)
    python = pneumarm.run(experiment, pneumarm.PvaController.from_experiment(experiment))
    assert python.log.tobytes() == cpp.log.tobytes()


class Recorder:
    """Holds 0 V and keeps what it was given."""

    def reset(self, cycle):
        self.cycle = cycle
        self.views = []
        self.copies = []
        self.references = []

    def __call__(self, sample):
        if len(self.copies) < 3:
            self.views.append(sample)
            self.copies.append(sample.copy())
            self.references.append(self.cycle.reference(sample.t_s))
        return 0.0


def test_the_sample_is_a_view_valid_during_its_call_and_the_cycle_during_its_run():
    controller = Recorder()
    run = pneumarm.run(EXPERIMENTS / "mass_134_spva.yaml", controller)
    for k, copy in enumerate(controller.copies):
        assert copy.t_s == run.log["t"][k]
        assert copy.piston_position_m == run.log["y"][k]
        assert copy.pressure_a_pa == run.log["p1"][k]
        assert copy.pressure_b_pa == run.log["p2"][k]
        assert copy.q3_m == run.log["q3"][k]
        assert controller.references[k][0] == run.log["y_d"][k]
    # the three views were one object, which refuses to be read after its period
    assert controller.views[0] is controller.views[1]
    with pytest.raises(RuntimeError, match="sample.copy()"):
        controller.views[0].t_s
    with pytest.raises(RuntimeError, match="ended"):
        controller.cycle.reference(0.0)
    # no feedback gains reported: the log's gain columns are zero, the command 0 V
    assert not run.log["kp"].any() and not run.log["u"].any()


class Failing:
    def reset(self, cycle):
        self.calls = 0

    def __call__(self, sample):
        self.calls += 1
        if sample.t_s > 0.5:
            raise ZeroDivisionError("the law failed at %.4f s" % sample.t_s)
        return 0.0


def test_what_a_controller_raises_stops_the_run_and_is_raised_by_run():
    controller = Failing()
    with pytest.raises(ZeroDivisionError, match="failed at 0.5004 s"):
        pneumarm.run(EXPERIMENTS / "mass_134_spva.yaml", controller)
    assert controller.calls == 279  # periods 0..278, t = 278 x 1.8 ms = 0.5004 s


def test_a_command_that_is_not_a_number_is_a_type_error():
    class Text:
        def reset(self, cycle):
            pass

        def __call__(self, sample):
            return "5 V"

    with pytest.raises(TypeError):
        pneumarm.run(EXPERIMENTS / "mass_134_spva.yaml", Text())


def test_an_object_without_reset_is_refused_before_the_run():
    with pytest.raises(TypeError, match="reset"):
        pneumarm.run(EXPERIMENTS / "mass_134_spva.yaml", lambda sample: 0.0)


def test_commands_beyond_the_valve_range_are_held_to_it():
    class BangBang:
        def reset(self, cycle):
            self.max_v = cycle.max_command_v
            self.k = 0

        def __call__(self, sample):
            self.k += 1
            return 1e3 if self.k % 2 else -1e3

    controller = BangBang()
    run = pneumarm.run(EXPERIMENTS / "mass_134_spva.yaml", controller)
    assert controller.max_v == 5.0
    assert (run.log["u"][0::2] == 5.0).all() and (run.log["u"][1::2] == -5.0).all()
