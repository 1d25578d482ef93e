// run_experiment: one experiment through the one loop (experiment::RunExperiment) with
// its own controller or a Python one, the GIL released while the library runs; the
// run's log kept in C++ and seen from Python as a read-only numpy structured array
// over the same rows (the columns of log.csv, no copy), its metrics as metrics.json.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/experiment/metrics.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/io/hw/run_log.hpp"
#include "python_controller.hpp"
#include "run_result.hpp"

namespace pneumarm::python {
namespace {

// the numpy type of one row: the log's columns at their LogRow fields' offsets
py::dtype LogRowType() {
  py::list names, formats, offsets;
  const io::LogRow probe;
  const char* base = reinterpret_cast<const char*>(&probe);
  for (std::size_t i = 0; i < io::LogColumns().size(); ++i) {
    names.append(io::LogColumns()[i]);
    formats.append("<f8");
    offsets.append(reinterpret_cast<const char*>(&(probe.*io::LogFields()[i])) - base);
  }
  py::dict d;
  d["names"] = names;
  d["formats"] = formats;
  d["offsets"] = offsets;
  d["itemsize"] = sizeof(io::LogRow);
  return py::dtype::from_args(d);
}

// the rows of `run` (whose Python object is `owner`, kept alive by the array)
py::array LogArray(const RunResult& run, py::handle owner) {
  // made once and never released: a static Python object would outlive the interpreter
  static const py::handle type = LogRowType().release();
  py::array a(py::reinterpret_borrow<py::dtype>(type), {static_cast<py::ssize_t>(run.rows.size())},
              {static_cast<py::ssize_t>(sizeof(io::LogRow))}, run.rows.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

std::shared_ptr<RunResult> Run(const experiment::ExperimentSpec& spec, py::object controller) {
  std::optional<PythonController> law;
  if (!controller.is_none()) law.emplace(std::move(controller), spec.control_period_s);
  auto run = std::make_shared<RunResult>();
  run->spec = spec;
  try {
    CallLibrary([&] {
      const sim::ArmModel model = experiment::BuildArmModel(spec);
      run->rows = experiment::RunExperiment(spec, model, {}, law ? &*law : nullptr);
      run->metrics = experiment::ComputeMetrics(run->rows, spec.joint1);
    });
  } catch (...) {
    // what the Python controller raised, rather than the safe stop it caused
    if (law) law->RethrowIfFailed();
    throw;
  }
  return run;
}

}  // namespace

void BindRun(py::module_& m) {
  py::class_<RunResult, std::shared_ptr<RunResult>>(m, "_RunResult")
      .def_property_readonly(
          "log", [](py::object self) { return LogArray(self.cast<const RunResult&>(), self); })
      .def_property_readonly(
          "metrics_json",
          [](const RunResult& r) { return experiment::MetricsToJson(r.metrics).dump(); })
      .def_readonly("experiment", &RunResult::spec)
      .def(
          "save",
          [](const RunResult& r, const std::filesystem::path& dir) {
            CallLibrary([&] {
              config::StagingDir out(dir, "out", "run",
                                     {r.spec.file, r.spec.robot_file, r.spec.model_file});
              experiment::WriteRunFiles(out.path(), r.rows, r.metrics);
              out.Commit();
            });
          },
          py::arg("out"));
  m.def("run_experiment", &Run, py::arg("experiment"), py::arg("controller") = py::none());
  m.def("log_columns", &io::LogColumns);
}

}  // namespace pneumarm::python
