// pneumarm sweep: the cases of a sweep file on threads -> DIR/results.csv and
// DIR/summary.json; --shard K/N for one slice, `sweep gather` to merge slices, and
// --slurm for a Slurm job array that does both.

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "output_options.hpp"
#include "set_option.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/plot/gnuplot.hpp"
#include "pneumarm/sweep/gather.hpp"
#include "pneumarm/sweep/results_table.hpp"
#include "pneumarm/sweep/slurm_job.hpp"
#include "pneumarm/sweep/sweep_analysis.hpp"
#include "pneumarm/sweep/sweep_runner.hpp"
#include "pneumarm/sweep/sweep_spec.hpp"

namespace pneumarm::cli {
namespace {

struct Options {
  std::string sweep_file;
  std::string out;
  int jobs = 0;
  std::string shard;
  bool slurm = false;
  std::size_t array = 0;
  bool submit = false;
  bool wait = false;
  double wait_timeout_s = 86400.0;
  std::string spec_hash;  // the job script's: the sweep as the submitting command checked it
  std::string job_dir;    // the job script's: run as a task of the job array in this folder
  std::string job_id;     // ... whose id this is
  std::vector<std::string> gather_dirs;
  std::string gather_out;
  std::vector<std::string> analyze_dirs;
  std::string analyze_out;
  SetOption set;  // --set KEY=VALUE over the sweep file
};

// a bar on stderr when it is a terminal: [#####.....] done/total cases, failed
sweep::Progress ProgressBar() {
  if (!isatty(STDERR_FILENO)) return {};
  return [](std::size_t done, std::size_t total, std::size_t failed) {
    constexpr std::size_t kWidth = 40;
    const std::size_t filled = total ? done * kWidth / total : kWidth;
    std::fprintf(stderr, "\r[%s%s] %zu/%zu cases, %zu failed", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(), done, total, failed);
    if (done == total) std::fputc('\n', stderr);
    std::fflush(stderr);
  };
}

int RunSlurm(const Options& o, const sweep::SweepSpec& s) {
  sweep::SlurmJob job;
  job.program = std::filesystem::canonical("/proc/self/exe");
  job.sweep_file = std::filesystem::absolute(o.sweep_file).lexically_normal();
  job.dir = std::filesystem::absolute(o.out).lexically_normal();
  job.name = s.name;
  job.hash = s.hash;
  job.array = o.array ? o.array : std::min<std::size_t>(s.cases.size(), 64);
  if (job.array > s.cases.size()) {
    throw InputError("--array " + std::to_string(job.array) + ": more tasks than the " +
                     std::to_string(s.cases.size()) + " cases of " + o.sweep_file);
  }
  job.jobs_per_task = o.jobs ? o.jobs : 1;
  job.set = o.set.given;
  sweep::WriteSlurmScript(job);
  std::printf("%s: %zu cases in %zu array tasks: %s/sweep.sbatch, the last task gathers -> %s\n",
              s.name.c_str(), s.cases.size(), job.array, job.dir.c_str(),
              sweep::ResultDir(job.dir).c_str());
  if (!o.submit) return 0;
  const sweep::SubmittedJob submitted = sweep::SubmitSlurm(job.dir);
  std::printf("submitted: job array %s\n", submitted.array_job.c_str());
  std::fflush(stdout);
  if (!o.wait) return 0;
  sweep::WaitForResult(submitted, 1.0, o.wait_timeout_s);
  std::printf("gathered: %s\n", sweep::ResultDir(job.dir).c_str());
  return 0;
}

// merges the shard folders into `out` (replaced when complete); `option` names `out`;
// `records` go into it with the table (a job array's DIR/result: the tasks' set.yaml)
void Gather(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out,
            const std::string& option, config::FolderRecords records = {}) {
  const sweep::ResultsTable table = sweep::GatherShards(dirs);
  config::StagingDir staged(out, option, "sweep gather", dirs, std::move(records));
  sweep::WriteTable(staged.path(), table);
  staged.Commit();
  std::printf("%s: %zu cases gathered from %zu shards -> %s\n", table.sweep.c_str(),
              table.rows.size(), dirs.size(), out.c_str());
}

int RunLocal(const Options& o, const sweep::SweepSpec& s) {
  const sweep::Shard shard = o.shard.empty() ? sweep::Shard{} : sweep::ParseShard(o.shard, "--shard");
  // a job array's task claims its cases in the job folder, its own slice first, and
  // takes over the other slices' ends when it is done first
  const bool task = !o.job_dir.empty();
  const std::vector<std::size_t> indices = task ? sweep::ClaimOrder(s.cases.size(), shard)
                                                : sweep::ShardCases(s.cases.size(), shard);
  sweep::Claim claim;
  if (task) {
    claim = [&o, &shard](std::size_t index) {
      return sweep::ClaimCase(o.job_dir, o.job_id, index, shard.index);
    };
  }
  if (task) config::MakeOutputFolderInPlace(o.job_dir, "--job-dir", "sweep", {s.file, s.base_file});
  const std::filesystem::path target =
      task ? sweep::ShardDir(o.job_dir, shard.index) : std::filesystem::path(o.out);
  config::StagingDir out(target, task ? "--job-dir" : "--out", "sweep", {s.file, s.base_file},
                         o.set.Records(s.file));
  // SIGINT / SIGTERM stop the cases (a stopped case would be a row with its error:
  // the sweep as a whole is refused instead, and the staging folder goes)
  const config::InterruptionScope signals;
  std::vector<sweep::CaseResult> results =
      sweep::RunCases(s, indices, o.jobs, ProgressBar(), claim);
  config::ThrowIfInterrupted();
  std::sort(results.begin(), results.end(),
            [](const sweep::CaseResult& a, const sweep::CaseResult& b) { return a.index < b.index; });
  sweep::ResultsTable table = sweep::MakeTable(s, shard, results);
  table.claimed = task;
  sweep::WriteTable(out.path(), table);
  out.Commit();
  std::size_t failed = 0;
  for (const sweep::CaseResult& r : results) failed += r.ok ? 0 : 1;
  std::printf("%s: %zu of %zu cases (shard %zu/%zu%s), %zu failed -> %s\n", s.name.c_str(),
              results.size(), s.cases.size(), shard.index, shard.count, task ? ", claimed" : "",
              failed, target.c_str());
  std::fflush(stdout);
  // a task of a job array: the last of the N to finish gathers
  if (task && sweep::MarkShardDone(o.job_dir, o.job_id, shard.index, shard.count)) {
    std::vector<std::filesystem::path> shards;
    for (std::size_t k = 1; k <= shard.count; ++k) shards.push_back(sweep::ShardDir(o.job_dir, k));
    // the gathered folder records the job's --set values as each shard's does
    Gather(shards, sweep::ResultDir(o.job_dir), "--job-dir", o.set.Records(s.file));
  }
  return 0;
}

// sweep analyze: statistics of one sweep's results, or of two over the same cases
int RunAnalyze(const Options& o) {
  if (o.analyze_dirs.size() > 2) {
    throw InputError("sweep analyze: one results folder, or two over the same cases (got " +
                     std::to_string(o.analyze_dirs.size()) + ")");
  }
  // everything is read and checked before the output folder is made
  std::vector<sweep::ResultsTable> tables;
  std::vector<sweep::SweepStatistics> stats;
  for (const std::string& dir : o.analyze_dirs) {
    tables.push_back(sweep::ReadTable(dir));
    stats.push_back(sweep::AnalyseSweep(tables.back(), dir));
  }
  std::vector<sweep::PairedComparison> paired;
  if (tables.size() == 2) {
    paired = sweep::ComparePaired(tables[0], o.analyze_dirs[0], tables[1], o.analyze_dirs[1]);
  }
  plot::FindGnuplot();
  config::StagingDir out(
      o.analyze_out, "--out", "sweep analyze",
      std::vector<std::filesystem::path>(o.analyze_dirs.begin(), o.analyze_dirs.end()));
  const config::InterruptionScope signals;
  const std::string text = sweep::AnalysisText(stats, paired);
  config::WriteFileAtomically(out.path() / "analysis.json",
                              sweep::AnalysisJson(stats, paired).dump(1) + "\n");
  config::WriteFileAtomically(out.path() / "analysis.txt", text);
  sweep::WriteHistograms(out.path(), stats);
  config::ThrowIfInterrupted();
  out.Commit();
  std::fputs(text.c_str(), stdout);
  std::printf("\n-> %s/analysis.json, analysis.txt, histogram_*.png\n", o.analyze_out.c_str());
  return 0;
}

}  // namespace

void RegisterSweep(CLI::App& app, Runner& run) {
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run the cases of a sweep file (config/sweeps/*.yaml): DIR/results.csv (one row per case: "
      "its values, its metrics or its error) and DIR/summary.json; the same sweep twice gives "
      "identical output");
  cmd->add_option("sweep", opt->sweep_file, "Sweep file, e.g. config/sweeps/smoke.yaml")
      ->check(CLI::ExistingFile);
  AddOutputOption(cmd, "--out", opt->out, "Output folder (replaced when complete; with --slurm the "
                                     "job's folder)");
  cmd->add_option("--jobs", opt->jobs, "Parallel cases (default: one per core; with --slurm "
                                       "the threads of each task, default 1)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--shard", opt->shard, "Run only slice K of N (K/N, 1 <= K <= N)");
  cmd->add_flag("--slurm", opt->slurm, "Write a Slurm job array (DIR/sweep.sbatch) instead of "
                                       "running: its tasks claim the cases (task K its slice K "
                                       "first), the last to finish gathers DIR/result");
  cmd->add_option("--array", opt->array, "With --slurm: array tasks, one shard each "
                                         "(default: the cases, at most 64)")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--submit", opt->submit, "With --slurm: submit the job array and print its id");
  cmd->add_flag("--wait", opt->wait, "With --submit: wait until DIR/result is gathered (exit 2 "
                                     "when a task failed)");
  cmd->add_option("--wait-timeout", opt->wait_timeout_s,
                  "With --wait: give up after this many seconds (default 86400)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--spec-hash", opt->spec_hash,
                  "The job script's: the spec hash the submitting command validated; when the "
                  "files still hash to it, the per-parameter checks are not repeated");
  AddOutputOption(cmd, "--job-dir", opt->job_dir,
                  "The job script's, with --shard K/N and --job-id: run as task K of the job "
                  "array in this folder (claim cases, slice K first, into DIR/shards/K; the "
                  "last task to finish gathers the N shards into DIR/result)");
  cmd->add_option("--job-id", opt->job_id, "With --job-dir: the job array's id");
  AddSetOption(cmd, opt->set);

  CLI::App* gather = cmd->add_subcommand(
      "gather", "Merge the shard folders of one sweep into the unsharded DIR/results.csv and "
                "DIR/summary.json (refuses shards of another sweep, missing or repeated ones)");
  gather->add_option("shards", opt->gather_dirs, "Shard folders (--out of sweep --shard K/N)")
      ->required()
      ->check(CLI::ExistingDirectory);
  AddOutputOption(gather, "--out", opt->gather_out, "Output folder (replaced when complete)")
      ->required();

  CLI::App* analyze = cmd->add_subcommand(
      "analyze", "Statistics of a sweep's results: each metric's distribution (histograms), the "
                 "Spearman rank correlation of each varied parameter with each metric; with two "
                 "folders over the same cases (e.g. SPVA and PPVA on the same sampled rigs), per "
                 "metric the fraction of cases where the first is below the second");
  analyze->add_option("results", opt->analyze_dirs, "One or two folders of sweep results")
      ->required()
      ->check(CLI::ExistingDirectory);
  AddOutputOption(analyze, "--out", opt->analyze_out,
                      "Output folder: analysis.json, analysis.txt, histogram_<metric>.png "
                      "(replaced when complete)")
      ->required();
  cmd->require_subcommand(0, 1);

  cmd->callback([opt, gather, analyze, &run] {
    // the Slurm job's fields (WriteSlurmScript) as the command line gives them
    const FlagNames slurm_job{
        {"dir", "--out"}, {"sweep_file", "the sweep file"}, {"program", "the pneumarm program"}};
    run = NamingFlags(slurm_job, [opt, gather, analyze] {
      if (analyze->parsed()) {
        if (!opt->sweep_file.empty()) {
          throw InputError("sweep analyze: takes results folders, not a sweep file ('" +
                           opt->sweep_file + "')");
        }
        return RunAnalyze(*opt);
      }
      if (gather->parsed()) {
        if (!opt->sweep_file.empty()) {
          throw InputError("sweep gather: takes shard folders, not a sweep file ('" +
                           opt->sweep_file + "')");
        }
        Gather(std::vector<std::filesystem::path>(opt->gather_dirs.begin(), opt->gather_dirs.end()),
               opt->gather_out, "--out");
        return 0;
      }
      if (opt->sweep_file.empty()) throw InputError("sweep: a sweep file is required");
      if (!opt->job_dir.empty()) {
        if (!opt->out.empty()) {
          throw InputError("--out and --job-dir: a job array's task writes DIR/shards/K");
        }
        if (opt->shard.empty() || opt->job_id.empty() || opt->slurm) {
          throw InputError("--job-dir: a job array's task, it needs --shard K/N and --job-id "
                           "and no --slurm");
        }
        if (opt->job_id.find_first_not_of("0123456789") != std::string::npos) {
          throw InputError("--job-id: expected a Slurm job id (digits), got '" + opt->job_id + "'");
        }
      } else if (!opt->job_id.empty()) {
        throw InputError("--job-id needs --job-dir");
      } else if (opt->out.empty()) {
        throw InputError("sweep: --out is required");
      }
      if (!opt->slurm && (opt->array || opt->submit)) {
        throw InputError(std::string(opt->array ? "--array" : "--submit") + " needs --slurm");
      }
      if (opt->wait && !opt->submit) throw InputError("--wait needs --submit");
      if (opt->slurm && !opt->shard.empty()) {
        throw InputError("--shard and --slurm: the job array runs every shard");
      }
      const sweep::SweepSpec s =
          sweep::LoadSweep(opt->sweep_file, opt->spec_hash, opt->set.Values());
      return opt->slurm ? RunSlurm(*opt, s) : RunLocal(*opt, s);
    });
  });
}

}  // namespace pneumarm::cli
