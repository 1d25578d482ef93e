#pragma once
// The parts of the `pneumarm._pneumarm` extension module, each adding its classes and
// functions to the module (module.cpp calls them in order), and what they share: how
// the library is called from Python (the GIL released, a stop signal turned into
// KeyboardInterrupt, the library's errors into pneumarm.InputError).

#include <pybind11/pybind11.h>

#include <utility>

#include "pneumarm/config/interruption.hpp"

namespace pneumarm::python {

namespace py = pybind11;

// pneumarm.InputError (a ValueError) and the translation of the library's errors
void BindErrors(py::module_& m);
// pneumarm.Experiment, load_experiment
void BindExperiment(py::module_& m);
// pneumarm.Sample, the read-only view a controller is called with
void BindSample(py::module_& m);
// pneumarm.Cycle, PvaController, gains()
void BindControl(py::module_& m);
// run_experiment: the one loop with the spec's or a Python controller; the run's log
void BindRun(py::module_& m);
// reproduce, sweep, identify, inertia: the library calls of the commands of the same names
void BindCommands(py::module_& m);

// calls `work` with the GIL released and SIGINT / SIGTERM recorded by the library
// (config::InterruptionScope) instead of Python's handler, which is restored after; a
// stop signal ends the work with config::Interrupted, which BindErrors turns into
// KeyboardInterrupt
template <typename Work>
auto CallLibrary(Work&& work) {
  const config::InterruptionScope signals;
  const py::gil_scoped_release released;
  return std::forward<Work>(work)();
}

}  // namespace pneumarm::python
