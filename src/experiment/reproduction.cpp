#include "pneumarm/experiment/reproduction.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <map>
#include <memory>
#include <thread>
#include <tuple>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/config/worker_threads.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/experiment/metrics.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::experiment {
namespace {

RunKey KeyOf(const ExperimentSpec& spec) {
  return {spec.mass_case, ControllerName(spec.controller)};
}

}  // namespace

std::vector<std::uint64_t> NoiseSeeds(int count, std::uint64_t first) {
  if (count < 1) throw InputError("noise seeds: at least 1, got " + std::to_string(count));
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < count; ++k) seeds.push_back(first + static_cast<std::uint64_t>(k));
  return seeds;
}

Reproduction RunReproduction(const ReproductionOptions& options) {
  Reproduction r;
  for (const std::string& f : options.experiment_files) {
    r.specs.push_back(LoadExperiment(options.experiments_dir / f, options.set));
    if (!options.robot_file.empty()) {
      ApplyRobotProfile(options.robot_file, &r.specs.back());
      if (!options.set.values.empty()) r.specs.back() = WithValues(r.specs.back(), options.set);
    }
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

  // job j < specs.size(): spec j at its own seed, its log kept; beyond: a paper run at a
  // later seed, its metrics only (the logs of every seed would not fit a small machine)
  const std::size_t n = r.specs.size();
  r.seeds = NoiseSeeds(options.seeds, n > 0 ? r.specs.front().seed : 1);
  struct Job {
    std::size_t spec;
    std::size_t seed_offset;
  };
  std::vector<Job> jobs;
  for (std::size_t i = 0; i < n; ++i) jobs.push_back({i, 0});
  for (std::size_t k = 1; k < r.seeds.size(); ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      if (IsPaperRun(KeyOf(r.specs[i]))) jobs.push_back({i, k});
    }
  }
  std::vector<std::vector<io::LogRow>> logs(n);
  std::vector<RunMetrics> metrics(jobs.size());
  std::vector<std::exception_ptr> errors(jobs.size());
  std::atomic<std::size_t> next{0};
  const unsigned threads =
      static_cast<unsigned>(config::WorkerThreads(static_cast<int>(options.jobs)));
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> workers;
  for (unsigned w = 0; w < std::min<std::size_t>(threads, jobs.size()); ++w) {
    workers.emplace_back([&] {
      for (std::size_t j = next++; j < jobs.size(); j = next++) {
        try {
          ExperimentSpec spec = r.specs[jobs[j].spec];
          spec.seed += jobs[j].seed_offset;
          std::vector<io::LogRow> log = RunExperiment(spec, *model_of[jobs[j].spec]);
          metrics[j] = ComputeMetrics(log, spec.joint1);
          if (jobs[j].seed_offset == 0) logs[jobs[j].spec] = std::move(log);
        } catch (...) {
          errors[j] = std::current_exception();
        }
      }
    });
  }
  for (std::thread& t : workers) t.join();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }

  r.paper_runs_by_seed.assign(r.seeds.size(), {});
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const RunKey key = KeyOf(r.specs[jobs[j].spec]);
    if (IsPaperRun(key)) {
      r.paper_runs_by_seed[jobs[j].seed_offset][key] = metrics[j];
    } else {
      r.extra_runs[key] = metrics[j];
    }
    if (jobs[j].seed_offset == 0) r.logs[key] = std::move(logs[jobs[j].spec]);
  }
  r.paper_runs = r.paper_runs_by_seed.front();
  return r;
}

std::string FormatReproductionReport(const Reproduction& r, const PaperTable3& paper) {
  std::string text = FormatTable3Report(r.paper_runs, paper);
  if (r.seeds.size() > 1) text += "\n" + FormatTable3OverSeeds(r.paper_runs_by_seed, r.seeds, paper);
  return text;
}

void WriteReproduction(const std::filesystem::path& dir, const Reproduction& r,
                       const PaperTable3& paper) {
  for (const ExperimentSpec& spec : r.specs) {
    config::ThrowIfInterrupted();  // the logs are large: a stop signal is honoured between them
    const std::filesystem::path run_dir = dir / "runs" / spec.name;
    std::filesystem::create_directories(run_dir);
    const std::vector<io::LogRow>& rows = r.logs.at(KeyOf(spec));
    WriteRunFiles(run_dir, rows, ComputeMetrics(rows, spec.joint1));
  }
  WriteTable3(dir, r.paper_runs);
  WriteTable3OverSeeds(dir, r.paper_runs_by_seed, r.seeds, paper);
  WriteExtraRuns(dir / "extra_runs.json", r.extra_runs);
  config::WriteFileAtomically(dir / "report.txt", FormatReproductionReport(r, paper));
  WritePaperFigures(dir / "figures", r.logs);
}

ReproduceResult Reproduce(const ReproduceRequest& request) {
  namespace fs = std::filesystem;
  const ReproductionOptions& options = request.options;
  ReproduceResult result;
  const fs::path paper_file = config::DataPath(kPaperTable3RelativePath);
  result.paper = LoadPaperTable3(paper_file);
  // bad input is refused before the runs: the output folder (staged), the further
  // outputs, the second profile
  if (!request.out && (!request.outputs.empty() || !request.records.empty())) {
    throw InputError(request.out_option + ": the reproduction's further outputs (the video) "
                     "are written into its output folder: give one");
  }
  std::optional<config::StagingDir> out;
  if (request.out) {
    out.emplace(*request.out, request.out_option, "reproduce",
                std::vector<fs::path>{options.experiments_dir, paper_file}, request.records);
    for (const ReproductionOutput& o : request.outputs) o.check(out->path());
  }
  std::optional<ReproductionOptions> rig_options;
  if (!request.robot_file.empty()) {
    rig_options = options;
    rig_options->robot_file = request.robot_file;
    const std::string robot = request.robot_file.string();
    // the profile is read, and each experiment's model built with it (refused if they
    // do not fit together), before any run; a refusal names the profile
    for (const std::string& f : rig_options->experiment_files) {
      ExperimentSpec probe = LoadExperiment(options.experiments_dir / f, options.set);
      try {
        ApplyRobotProfile(rig_options->robot_file, &probe);
        if (!options.set.values.empty()) probe = WithValues(probe, options.set);
        BuildArmModel(probe);
      } catch (const InputError& e) {
        const std::string what = e.what();
        if (what.rfind(robot, 0) == 0) throw;  // it names the profile's key
        throw InputError(request.robot_option + " " + robot + ": the profile does not fit " +
                         (options.experiments_dir / f).string() + ": " + what);
      }
    }
  }
  result.nominal = RunReproduction(options);
  if (out) {
    WriteReproduction(out->path(), result.nominal, result.paper);
    for (const ReproductionOutput& o : request.outputs) o.write(out->path(), result.nominal);
  }
  result.report = FormatReproductionReport(result.nominal, result.paper);
  if (rig_options) {
    result.rig = RunReproduction(*rig_options);
    if (out) WriteReproduction(out->path() / "rig", *result.rig, result.paper);
    result.rig_report = FormatReproductionReport(*result.rig, result.paper);
    const std::vector<std::uint64_t>& seeds = result.nominal.seeds;
    // over the seeds: each figure's mean
    if (seeds.size() > 1) {
      result.comparison = "Each figure the mean over " + std::to_string(seeds.size()) +
                          " noise seeds (run seeds " + std::to_string(seeds.front()) + ".." +
                          std::to_string(seeds.back()) + "); max |u| the largest.\n";
    }
    result.comparison += FormatProfileComparison(
        MeanOverSeeds(result.nominal.paper_runs_by_seed),
        MeanOverSeeds(result.rig->paper_runs_by_seed), result.paper,
        {{"134", "ppva"}, {"134", "spva"}}, request.robot_file.stem().string());
    if (out) config::WriteFileAtomically(out->path() / "profiles.txt", result.comparison);
  }
  config::ThrowIfInterrupted();
  if (out) out->Commit();
  return result;
}

}  // namespace pneumarm::experiment
