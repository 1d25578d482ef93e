// pneumarm compare: every controller of a comparison file on the same sampled rigs,
// locally, one slice with --shard, gathered with --shards or on Slurm with --slurm: the
// options read into a sweep::CompareRequest and the library's sweep::Compare run
// (sweep/comparison_run.hpp, which Python calls too).

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "output_options.hpp"
#include "set_option.hpp"
#include "pneumarm/sweep/comparison_run.hpp"

namespace pneumarm::cli {
namespace {

struct CompareOptions {
  std::string file;
  std::string out;
  int jobs = 0;
  std::string shard;
  bool slurm = false;
  std::size_t array = 0;
  double wait_timeout_s = 86400.0;
  std::vector<std::string> shards;
  SetOption set;  // --set KEY=VALUE over the comparison file
};

}  // namespace

void RegisterCompare(CLI::App& app, Runner& run) {
  auto opt = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Run every controller of a comparison file (config/comparisons/*.yaml) on the same "
      "sampled rigs and compare them: per law the distributions of the Table 3 metrics and "
      "the chattering, per pair the fraction of rigs where A is below B (95 % Wilson "
      "interval), box plots and each law's tracking error on one rig");
  cmd->add_option("comparison", opt->file, "Comparison file, e.g. "
                                           "config/comparisons/variable_uncertainty.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  AddOutputOption(cmd, "--out", opt->out,
                  "Output folder (replaced when complete; with --slurm filled in place by the "
                  "jobs)")
      ->required();
  cmd->add_option("--jobs", opt->jobs, "Parallel cases (default: one per core; with --slurm "
                                       "the threads of each task, default 1)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--shard", opt->shard, "Run only slice K of N (K/N) of every controller's "
                                         "rigs: DIR/runs/<law> only; --shards gathers them");
  cmd->add_option("--shards", opt->shards, "Gather the --shard K/N folders of this "
                                           "comparison and analyse them")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--slurm", opt->slurm, "Run each controller's rigs as a Slurm job array, "
                                       "submit them and wait, then analyse");
  cmd->add_option("--array", opt->array, "With --slurm: array tasks per controller (default: "
                                         "the rigs, at most 64)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--wait-timeout", opt->wait_timeout_s,
                  "With --slurm: give up after this many seconds per job (default 86400)")
      ->check(CLI::PositiveNumber);
  AddSetOption(cmd, opt->set);
  cmd->callback([opt, &run] {
    const FlagNames slurm_job{
        {"dir", "--out"}, {"sweep_file", "the comparison's sweeps"}, {"program", "the pneumarm program"}};
    run = NamingFlags(slurm_job, [opt] {
      sweep::CompareRequest request;
      request.file = opt->file;
      request.out = opt->out;
      request.jobs = opt->jobs;
      request.shard = opt->shard;
      request.shards.assign(opt->shards.begin(), opt->shards.end());
      request.slurm = opt->slurm;
      request.array = opt->array;
      request.wait_timeout_s = opt->wait_timeout_s;
      request.set = opt->set.Values();
      request.records = opt->set.Records(request.file);
      request.progress = [](const std::string& line) {
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
      };
      const sweep::CompareResult r = sweep::Compare(request);
      std::fputs(r.markdown.c_str(), stdout);
      std::printf("%s\n", r.summary.c_str());
      return 0;
    });
  });
}

}  // namespace pneumarm::cli
