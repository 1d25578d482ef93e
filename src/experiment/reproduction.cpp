#include "pneumarm/experiment/reproduction.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <map>
#include <memory>
#include <thread>
#include <tuple>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/experiment/metrics.hpp"
#include "pneumarm/experiment/runner.hpp"

namespace pneumarm::experiment {
namespace {

RunKey KeyOf(const ExperimentSpec& spec) {
  return {spec.mass_case, ControllerName(spec.controller)};
}

}  // namespace

Reproduction RunReproduction(const ReproductionOptions& options) {
  Reproduction r;
  for (const std::string& f : options.experiment_files) {
    r.specs.push_back(LoadExperiment(options.experiments_dir / f));
    if (!options.robot_file.empty()) ApplyRobotProfile(options.robot_file, &r.specs.back());
  }
  // one compiled model per (model file, robot file, timestep, coupling), shared by its runs
  using ModelKey = std::tuple<std::string, std::string, double, pneumatics::PistonCoupling>;
  std::map<ModelKey, std::unique_ptr<sim::ArmModel>> models;
  std::vector<const sim::ArmModel*> model_of;
  for (const ExperimentSpec& s : r.specs) {
    const ModelKey key{s.model_file.string(), s.robot_file.string(), s.physics_timestep_s,
                       s.pneumatics.coupling};
    auto& slot = models[key];
    if (!slot) slot = std::make_unique<sim::ArmModel>(BuildArmModel(s));
    model_of.push_back(slot.get());
  }

  std::vector<std::vector<io::LogRow>> logs(r.specs.size());
  std::vector<std::exception_ptr> errors(r.specs.size());
  std::atomic<std::size_t> next{0};
  const unsigned jobs =
      options.jobs > 0 ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> workers;
  for (unsigned w = 0; w < std::min<std::size_t>(jobs, r.specs.size()); ++w) {
    workers.emplace_back([&] {
      for (std::size_t i = next++; i < r.specs.size(); i = next++) {
        try {
          logs[i] = RunExperiment(r.specs[i], *model_of[i]);
        } catch (...) {
          errors[i] = std::current_exception();
        }
      }
    });
  }
  for (std::thread& t : workers) t.join();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }

  for (std::size_t i = 0; i < r.specs.size(); ++i) {
    const RunKey key = KeyOf(r.specs[i]);
    const RunMetrics metrics = ComputeMetrics(logs[i], r.specs[i].joint1);
    (IsPaperRun(key) ? r.paper_runs : r.extra_runs)[key] = metrics;
    r.logs[key] = std::move(logs[i]);
  }
  return r;
}

void WriteReproduction(const std::filesystem::path& dir, const Reproduction& r,
                       const PaperTable3& paper) {
  for (const ExperimentSpec& spec : r.specs) {
    config::ThrowIfInterrupted();  // the logs are large: a stop signal is honoured between them
    const std::filesystem::path run_dir = dir / "runs" / spec.name;
    std::filesystem::create_directories(run_dir);
    const std::vector<io::LogRow>& rows = r.logs.at(KeyOf(spec));
    io::WriteLogCsv(run_dir / "log.csv", rows);
    WriteMetricsJson(run_dir / "metrics.json", ComputeMetrics(rows, spec.joint1));
  }
  WriteTable3(dir, r.paper_runs);
  WriteExtraRuns(dir / "extra_runs.json", r.extra_runs);
  config::WriteFileAtomically(dir / "report.txt", FormatTable3Report(r.paper_runs, paper));
  WritePaperFigures(dir / "figures", r.logs);
}

}  // namespace pneumarm::experiment
