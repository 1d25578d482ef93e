#include "pneumarm/sweep/comparison_run.hpp"

#include <algorithm>
#include <memory>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/plot/gnuplot.hpp"
#include "pneumarm/sweep/comparison_analysis.hpp"
#include "pneumarm/sweep/comparison_spec.hpp"
#include "pneumarm/sweep/gather.hpp"
#include "pneumarm/sweep/results_table.hpp"
#include "pneumarm/sweep/slurm_job.hpp"
#include "pneumarm/sweep/sweep_runner.hpp"

namespace pneumarm::sweep {
namespace {

namespace fs = std::filesystem;

fs::path RunsDir(const fs::path& dir, const std::string& label) { return dir / "runs" / label; }

std::vector<fs::path> Inputs(const ComparisonSpec& c) {
  return {c.file, c.rigs_file, c.rigs.base_file};
}

void Progress(const CompareRequest& r, const std::string& line) {
  if (r.progress) r.progress(line);
}

// the tracking error of the sweep's case `index`, run again as the sweep ran it
ErrorTrace TraceOf(const SweepSpec& s, std::size_t index, const std::string& label) {
  const CaseExperiment c = BuildCase(s, index);
  const sim::ArmModel model = experiment::BuildArmModel(c.spec);
  ErrorTrace trace{label, {}, {}};
  for (const io::LogRow& row : experiment::RunExperiment(c.spec, model)) {
    trace.t_s.push_back(row.t_s);
    trace.e_mm.push_back(1e3 * row.e_m);
  }
  return trace;
}

// the analysis of complete tables into `dir`: the tables, the statistics, the figures;
// returns comparison.md's tables
std::string WriteAnalysis(const fs::path& dir, const ComparisonSpec& c,
                          const std::vector<fs::path>& sweep_files,
                          const std::vector<ControllerResults>& results) {
  for (const ControllerResults& r : results) {
    fs::create_directories(RunsDir(dir, r.label));
    WriteTable(RunsDir(dir, r.label), r.table);
  }
  const ComparisonAnalysis analysis = AnalyseComparison(results);
  config::WriteFileAtomically(dir / "comparison.json",
                              ComparisonJson(c, results, analysis).dump(1) + "\n");
  config::WriteFileAtomically(dir / "distributions.csv", DistributionsCsv(analysis));
  config::WriteFileAtomically(dir / "pairwise.csv", PairwiseCsv(analysis));
  const std::string markdown = ComparisonMarkdown(analysis);
  config::WriteFileAtomically(dir / "comparison.md", "# " + c.name + "\n" + markdown);
  WriteBoxPlots(dir, analysis);
  std::vector<ErrorTrace> traces;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const SweepSpec s = LoadSweep(sweep_files[k], results[k].table.hash);
    traces.push_back(TraceOf(s, c.trace_case, results[k].label));
  }
  WriteErrorTraces(dir / "error_traces.png",
                   c.name + ": tracking error of each law on rig " + std::to_string(c.trace_case),
                   traces);
  config::ThrowIfInterrupted();
  return markdown;
}

CompareResult RunLocal(const CompareRequest& o, const ComparisonSpec& c) {
  const Shard shard = o.shard.empty() ? Shard{} : ParseShard(o.shard, "--shard");
  if (shard.count == 1) plot::FindGnuplot();
  config::StagingDir out(o.out, "--out", "compare", Inputs(c), o.records);
  const config::InterruptionScope signals;
  const std::vector<fs::path> files = WriteControllerSweeps(out.path(), c);
  std::vector<ControllerResults> results;
  for (std::size_t k = 0; k < c.controllers.size(); ++k) {
    const SweepSpec s = LoadSweep(files[k]);
    std::vector<CaseResult> cases = RunCases(s, ShardCases(s.cases.size(), shard), o.jobs);
    config::ThrowIfInterrupted();
    std::size_t failed = 0;
    for (const CaseResult& r : cases) failed += r.ok ? 0 : 1;
    Progress(o, c.controllers[k].label + ": " + std::to_string(cases.size()) + " of " +
                    std::to_string(s.cases.size()) + " rigs (shard " +
                    std::to_string(shard.index) + "/" + std::to_string(shard.count) + "), " +
                    std::to_string(failed) + " failed");
    results.push_back({c.controllers[k].label, MakeTable(s, shard, cases)});
  }
  CompareResult result;
  if (shard.count == 1) {
    result.markdown = WriteAnalysis(out.path(), c, files, results);
  } else {
    for (const ControllerResults& r : results) {
      fs::create_directories(RunsDir(out.path(), r.label));
      WriteTable(RunsDir(out.path(), r.label), r.table);
    }
  }
  out.Commit();
  result.summary = c.name + ": " + std::to_string(c.controllers.size()) + " controllers on " +
                   std::to_string(c.cases) + " rigs -> " + o.out.string();
  return result;
}

// the slices of `--shard K/N` runs gathered, controller by controller
CompareResult RunGather(const CompareRequest& o, const ComparisonSpec& c) {
  std::vector<ControllerResults> results;
  for (const ComparedController& controller : c.controllers) {
    std::vector<fs::path> dirs;
    for (const fs::path& d : o.shards) dirs.push_back(RunsDir(d, controller.label));
    results.push_back({controller.label, GatherShards(dirs)});
  }
  plot::FindGnuplot();
  std::vector<fs::path> inputs = Inputs(c);
  inputs.insert(inputs.end(), o.shards.begin(), o.shards.end());
  config::StagingDir out(o.out, "--out", "compare", inputs, o.records);
  const config::InterruptionScope signals;
  const std::vector<fs::path> files = WriteControllerSweeps(out.path(), c);
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (LoadSweep(files[k]).hash != results[k].table.hash) {
      throw InputError("--shards: the slices of " + c.controllers[k].label + " are of another "
                       "comparison than " + c.file.string() + " (spec hash " +
                       results[k].table.hash + ")");
    }
  }
  CompareResult result;
  result.markdown = WriteAnalysis(out.path(), c, files, results);
  out.Commit();
  result.summary = c.name + ": " + std::to_string(c.controllers.size()) +
                   " controllers gathered from " + std::to_string(o.shards.size()) +
                   " slices -> " + o.out.string();
  return result;
}

// one Slurm job array per controller, submitted together and waited for; the tables
// they gather are analysed into DIR (filled in place: the jobs write into it)
CompareResult RunSlurm(const CompareRequest& o, const ComparisonSpec& c) {
  plot::FindGnuplot();
  const fs::path dir = fs::absolute(o.out).lexically_normal();
  config::MakeOutputFolderInPlace(dir, "--out", "compare --slurm", Inputs(c));
  const std::vector<fs::path> files = WriteControllerSweeps(dir, c);
  config::WriteRecords(dir, o.records);
  std::vector<SubmittedJob> submitted;
  for (std::size_t k = 0; k < c.controllers.size(); ++k) {
    const SweepSpec s = LoadSweep(files[k]);
    SlurmJob job;
    job.program = o.program.empty() ? fs::canonical("/proc/self/exe") : o.program;
    job.sweep_file = files[k];
    job.dir = dir / "jobs" / c.controllers[k].label;
    job.name = s.name;
    job.hash = s.hash;
    job.array = o.array ? o.array : std::min<std::size_t>(s.cases.size(), 64);
    if (job.array > s.cases.size()) {
      throw InputError("--array " + std::to_string(job.array) + ": more tasks than the " +
                       std::to_string(s.cases.size()) + " rigs of " + o.file.string());
    }
    job.jobs_per_task = o.jobs ? o.jobs : 1;
    WriteSlurmScript(job);
    submitted.push_back(SubmitSlurm(job.dir));
    Progress(o, c.controllers[k].label + ": job array " + submitted.back().array_job + ", " +
                    std::to_string(job.array) + " tasks");
  }
  std::vector<ControllerResults> results;
  for (std::size_t k = 0; k < c.controllers.size(); ++k) {
    WaitForResult(submitted[k], 1.0, o.wait_timeout_s);
    results.push_back({c.controllers[k].label, ReadTable(ResultDir(submitted[k].dir))});
  }
  const config::InterruptionScope signals;
  CompareResult result;
  result.markdown = WriteAnalysis(dir, c, files, results);
  result.summary = c.name + ": " + std::to_string(c.controllers.size()) + " controllers on " +
                   std::to_string(c.cases) + " rigs on Slurm -> " + o.out.string();
  return result;
}

}  // namespace

CompareResult Compare(const CompareRequest& request) {
  const int modes = !request.shard.empty() + request.slurm + !request.shards.empty();
  if (modes > 1) throw InputError("compare: --shard, --shards and --slurm exclude each other");
  if (!request.slurm && request.array) throw InputError("--array needs --slurm");
  const ComparisonSpec c = LoadComparison(request.file, request.set);
  if (request.slurm) return RunSlurm(request, c);
  if (!request.shards.empty()) return RunGather(request, c);
  return RunLocal(request, c);
}

}  // namespace pneumarm::sweep
