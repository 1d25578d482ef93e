// pneumarm._pneumarm: the extension module under the pneumarm package (its pure-Python
// part, pneumarm/__init__.py, wraps it): the library's experiments, runs, controllers
// and commands, over the same code as the command line.

#include <pybind11/pybind11.h>

#include "bindings.hpp"

PYBIND11_MODULE(_pneumarm, m) {
  m.doc() = "pneumarm's library: experiments, runs in the one loop, controllers, commands";
  pneumarm::python::BindErrors(m);
  pneumarm::python::BindExperiment(m);
  pneumarm::python::BindSample(m);
  pneumarm::python::BindControl(m);
  pneumarm::python::BindRun(m);
  pneumarm::python::BindCommands(m);
}
