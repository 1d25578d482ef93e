// pneumarm reproduce: the paper's eight experiments, Table 3 beside the paper's, Figs. 4-9.

#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/experiment/atomic_file.hpp"
#include "pneumarm/experiment/reproduction.hpp"

namespace pneumarm::cli {

void RegisterReproduce(CLI::App& app, Runner& run) {
  struct Options {
    std::string out = "out/reproduce";
    std::string experiments;
    unsigned jobs = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Reproduce the paper: the eight runs of Table 3 (SPVA and PPVA at 86.5, 134, 180.5 kg "
      "and variable mass) plus PPVA on MuJoCo's inertia, in parallel; prints Table 3 beside "
      "the paper's, writes DIR/table3.csv, DIR/table3.json, DIR/extra_runs.json, "
      "DIR/report.txt, DIR/runs/*/ and the figures DIR/figures/fig4..fig9 (PNG)");
  cmd->add_option("--out", opt->out, "Output folder (replaced when complete)")->capture_default_str();
  cmd->add_option("--experiments", opt->experiments,
                  "Folder of the experiment files (default: the installed config/experiments)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--jobs", opt->jobs, "Parallel runs (default: one per core)");
  cmd->callback([opt, &run] {
    run = [opt] {
      experiment::ReproductionOptions options;
      options.experiments_dir = opt->experiments.empty()
                                    ? config::DataPath("config/experiments")
                                    : std::filesystem::path(opt->experiments);
      options.jobs = opt->jobs;
      const experiment::PaperTable3 paper =
          experiment::LoadPaperTable3(config::DataPath(experiment::kPaperTable3RelativePath));
      const experiment::Reproduction r = experiment::RunReproduction(options);
      experiment::StagingDir out(opt->out);
      experiment::WriteReproduction(out.path(), r, paper);
      out.Commit();
      std::cout << experiment::FormatTable3Report(r.paper_runs, paper);
      std::printf("\n%zu runs of %.0f s simulated in %.1f s wall time; outputs in %s\n",
                  r.specs.size(), r.specs.front().duration_s, r.wall_time_s, opt->out.c_str());
      return 0;
    };
  });
}

}  // namespace pneumarm::cli
