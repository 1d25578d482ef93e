// reproduce, sweep, compare, identify, inertia: the library calls the commands of the same names
// make, with the results as Python objects (runs as pneumarm runs, tables as numpy
// columns, reports as the commands' JSON).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/config/worker_threads.hpp"
#include "pneumarm/experiment/reproduction.hpp"
#include "pneumarm/identify/identify.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/render/reproduction_video.hpp"
#include "pneumarm/sim/inertia_validation.hpp"
#include "pneumarm/sim/model.hpp"
#include "pneumarm/sim/steiner_from_model.hpp"
#include "pneumarm/sweep/comparison_run.hpp"
#include "pneumarm/sweep/results_table.hpp"
#include "pneumarm/sweep/sweep_runner.hpp"
#include "pneumarm/sweep/sweep_spec.hpp"
#include "run_result.hpp"

namespace pneumarm::python {
namespace {

namespace fs = std::filesystem;

// a JSON document as Python objects
py::object FromJson(const nlohmann::ordered_json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// a reproduction's runs as Python runs, by experiment name
py::dict Runs(const experiment::Reproduction& r) {
  py::dict runs;
  for (const experiment::ExperimentSpec& spec : r.specs) {
    const experiment::RunKey key{spec.mass_case, experiment::ControllerName(spec.controller)};
    auto run = std::make_shared<RunResult>();
    run->spec = spec;
    run->rows = r.logs.at(key);
    run->metrics = r.paper_runs.count(key) ? r.paper_runs.at(key) : r.extra_runs.at(key);
    runs[py::str(spec.name)] = run;
  }
  return runs;
}

// reproduce: the eight Table 3 runs and the extra one (and with `robot` the same on
// that profile); {report, table3, runs, wall_time_s} (and rig, comparison)
py::dict Reproduce(std::optional<fs::path> experiments, int jobs, std::optional<fs::path> out,
                   std::optional<fs::path> robot, bool video, int seeds) {
  experiment::ReproduceRequest request;
  request.options.seeds = seeds;
  request.options.experiments_dir =
      experiments ? *experiments : config::DataPath("config/experiments");
  request.options.jobs = static_cast<unsigned>(config::WorkerThreads(jobs));
  request.out = out;
  request.out_option = "out";
  if (robot) request.robot_file = *robot;
  request.robot_option = "robot";
  if (video) {
    request.outputs.push_back(render::ReproductionVideo(request.options.experiments_dir, "video"));
  }
  experiment::ReproduceResult r;
  CallLibrary([&] { r = experiment::Reproduce(request); });
  py::dict d;
  d["report"] = r.report;
  d["table3"] = FromJson(experiment::Table3Json(r.nominal.paper_runs));
  d["runs"] = Runs(r.nominal);
  d["wall_time_s"] = r.nominal.wall_time_s;
  if (r.rig) {
    py::dict rig;
    rig["report"] = r.rig_report;
    rig["table3"] = FromJson(experiment::Table3Json(r.rig->paper_runs));
    rig["runs"] = Runs(*r.rig);
    rig["wall_time_s"] = r.rig->wall_time_s;
    d["rig"] = rig;
    d["comparison"] = r.comparison;
  }
  return d;
}

// compare: every controller of a comparison file on the same sampled rigs, as the
// command's sequence (sweep::Compare): locally, one slice (`shard` "K/N"), the slices
// gathered (`shards`), or on Slurm (`slurm`, whose tasks run `program`, the pneumarm
// command: this process is Python); {markdown, summary}
py::dict Compare(const fs::path& comparison, const fs::path& out, int jobs,
                 std::optional<std::string> shard, std::vector<fs::path> shards, bool slurm,
                 std::size_t array, std::optional<fs::path> program) {
  sweep::CompareRequest request;
  request.file = comparison;
  request.out = out;
  request.jobs = jobs;
  if (shard) request.shard = *shard;
  request.shards = std::move(shards);
  request.slurm = slurm;
  request.array = array;
  if (program) request.program = *program;
  sweep::CompareResult r;
  CallLibrary([&] {
    if (slurm && !program) {
      throw InputError("program: compare(slurm=True) needs the pneumarm program its tasks run");
    }
    r = sweep::Compare(request);
  });
  py::dict d;
  d["markdown"] = r.markdown;
  d["summary"] = r.summary;
  return d;
}

// a results table's column: numbers (empty cells NaN) if every cell is one, else text
py::object Column(const std::vector<std::string>& cells) {
  std::vector<double> numbers;
  numbers.reserve(cells.size());
  for (const std::string& c : cells) {
    if (c.empty()) {
      numbers.push_back(std::nan(""));
      continue;
    }
    char* end = nullptr;
    const double v = std::strtod(c.c_str(), &end);
    if (end != c.c_str() + c.size()) {
      return py::module_::import("numpy").attr("array")(py::cast(cells), "O");
    }
    numbers.push_back(v);
  }
  return py::array_t<double>(static_cast<py::ssize_t>(numbers.size()), numbers.data());
}

// sweep: every case of a sweep file on `jobs` threads; results.csv's columns
py::dict Sweep(const fs::path& file, int jobs) {
  sweep::ResultsTable table;
  std::vector<sweep::CaseResult> results;
  CallLibrary([&] {
    const sweep::SweepSpec s = sweep::LoadSweep(file);
    std::vector<std::size_t> indices(s.cases.size());
    for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = i;
    results = sweep::RunCases(s, indices, config::WorkerThreads(jobs));
    config::ThrowIfInterrupted();
    table = sweep::MakeTable(s, sweep::Shard{}, results);
  });
  // results.csv's columns from the table's rows: index, the parameters as written (as
  // numbers where every one is), the metrics (NaN where undefined or failed), the error
  const std::size_t n = table.rows.size();
  const std::size_t parameters = n == 0 ? 0 : table.rows.front().values.size();
  std::vector<double> index(n);
  std::vector<std::vector<std::string>> values(parameters, std::vector<std::string>(n));
  std::vector<std::vector<double>> metrics(table.header.size() - 2 - parameters,
                                           std::vector<double>(n));
  py::list errors;
  for (std::size_t r = 0; r < n; ++r) {
    const sweep::ResultRow& row = table.rows[r];
    index[r] = static_cast<double>(row.index);
    for (std::size_t j = 0; j < parameters; ++j) values[j][r] = row.values[j];
    for (std::size_t j = 0; j < metrics.size(); ++j) {
      metrics[j][r] = row.ran() ? row.metrics[j] : std::numeric_limits<double>::quiet_NaN();
    }
    errors.append(row.error);
  }
  py::dict d;
  d[py::str(table.header.front())] =
      py::array_t<double>(static_cast<py::ssize_t>(n), index.data()).attr("astype")("int64");
  for (std::size_t j = 0; j < parameters; ++j) d[py::str(table.header[1 + j])] = Column(values[j]);
  for (std::size_t j = 0; j < metrics.size(); ++j) {
    d[py::str(table.header[1 + parameters + j])] =
        py::array_t<double>(static_cast<py::ssize_t>(n), metrics[j].data());
  }
  d[py::str(table.header.back())] = py::module_::import("numpy").attr("array")(errors, "O");
  return d;
}

// identify: a log's linear model (eq. 4) and/or the piston model; {report, text, profile}
// (each keyword the `identify` option of the same name; docs/python.md)
py::dict Identify(const fs::path& log_file, const std::string& model,
                  std::optional<fs::path> robot, double mass_kg, double segment_s,
                  double validation_fraction, std::optional<fs::path> validate,
                  std::optional<double> time_tolerance, const std::vector<std::string>& optional,
                  std::optional<std::string> friction_from) {
  identify::IdentifyRequest request;
  request.log = log_file;
  if (robot) request.robot = *robot;
  if (validate) request.validate = *validate;
  request.model = model;
  request.mass_kg = mass_kg;
  request.segment_s = segment_s;
  request.validation_fraction = validation_fraction;
  if (time_tolerance) request.time_tolerance = *time_tolerance;
  request.optional = optional;
  if (friction_from) request.friction_from = *friction_from;  // else the command's default
  identify::IdentifyResult result;
  CallLibrary([&] { result = identify::Identify(identify::ReadIdentifyInputs(request)); });
  py::dict d;
  d["report"] = FromJson(result.json);
  d["text"] = result.text;
  d["profile"] = result.profile_text;
  return d;
}

// inertia: the Steiner law against MuJoCo's inertia over the workspace, as `inertia --json`
py::object Inertia(std::optional<fs::path> model_file) {
  nlohmann::ordered_json out;
  CallLibrary([&] {
    const fs::path file = model_file ? *model_file : config::DataPath("mjcf/scene.xml");
    const sim::Model model = sim::Model::LoadXml(file.string());
    const sim::ArmLayout layout = sim::ReadArmLayout(model.get(), file.string());
    const inertia::SteinerParams steiner =
        sim::SteinerParamsFromModel(model.get(), layout, file.string());
    const sim::InertiaComparison cmp =
        sim::CompareInertia(model.get(), layout, steiner, sim::InertiaGrid{});
    out = sim::InertiaComparisonJson(cmp);
  });
  return FromJson(out);
}

}  // namespace

void BindCommands(py::module_& m) {
  m.attr("DEFAULT_REPRODUCTION_SEEDS") = experiment::kDefaultReproductionSeeds;
  m.def("reproduce", &Reproduce, py::arg("experiments") = py::none(), py::arg("jobs") = 0,
        py::arg("out") = py::none(), py::arg("robot") = py::none(), py::arg("video") = false,
        py::arg("seeds") = experiment::kDefaultReproductionSeeds);
  m.def("sweep", &Sweep, py::arg("path"), py::arg("jobs") = 0);
  m.def("compare", &Compare, py::arg("comparison"), py::arg("out"), py::arg("jobs") = 0,
        py::arg("shard") = py::none(), py::arg("shards") = std::vector<fs::path>{},
        py::arg("slurm") = false, py::arg("array") = 0, py::arg("program") = py::none());
  m.def("identify", &Identify, py::arg("log"), py::arg("model") = "linear",
        py::arg("robot") = py::none(), py::arg("mass_kg") = 0.0, py::arg("segment_s") = 1.0,
        py::arg("validation_fraction") = 0.25, py::arg("validate") = py::none(),
        py::arg("time_tolerance") = py::none(), py::arg("optional") = std::vector<std::string>{},
        py::arg("friction_from") = py::none());
  m.def("inertia", &Inertia, py::arg("model") = py::none());
}

}  // namespace pneumarm::python
