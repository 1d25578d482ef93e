// pneumarm reproduce: the paper's eight experiments, Table 3 beside the paper's, Figs. 4-9.

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "output_options.hpp"
#include "set_option.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/experiment/reproduction.hpp"
#include "pneumarm/render/reproduction_video.hpp"

namespace pneumarm::cli {

void RegisterReproduce(CLI::App& app, Runner& run) {
  struct Options {
    std::string out = "out/reproduce";
    std::string experiments;
    unsigned jobs = 0;
    bool video = false;
    std::string robot;
    int seeds = experiment::kDefaultReproductionSeeds;
    SetOption set;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Reproduce the paper: the eight runs of Table 3 (SPVA and PPVA at 86.5, 134, 180.5 kg "
      "and variable mass) plus PPVA on MuJoCo's inertia, in parallel; prints Table 3 beside "
      "the paper's, writes DIR/table3.csv, DIR/table3.json, DIR/extra_runs.json, "
      "DIR/report.txt, DIR/runs/*/ and the figures DIR/figures/fig4..fig9 (PNG)");
  AddOutputOption(cmd, "--out", opt->out,
                  "Output folder: new, empty, or an earlier pneumarm output folder (replaced "
                  "when complete)")
      ->capture_default_str();
  cmd->add_option("--experiments", opt->experiments,
                  "Folder of the experiment files (default: the installed config/experiments)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--jobs", opt->jobs, "Parallel runs (default: one per core)");
  cmd->add_option("--robot", opt->robot,
                  "Also run the eight with this robot profile (e.g. config/robot_rig.yaml): "
                  "its outputs go to DIR/rig/, and DIR/profiles.txt shows both profiles beside "
                  "the paper with the 134 kg calibration rows marked and the held-out "
                  "prediction error per column")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seeds", opt->seeds,
                  "Noise seeds of the eight Table 3 runs: each at its experiment's seed s and "
                  "at s+1 .. s+N-1, every run independent; DIR/table3_seeds.{csv,json} and the "
                  "report give each figure's mean and standard deviation over them, the "
                  "claims at how many seeds they hold (logs, figures and table3.* are seed "
                  "s's)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  AddSetOption(cmd, opt->set);
  cmd->add_flag("--video", opt->video,
                "Also render DIR/variable_ppva.mp4, the variable-mass PPVA run (overview camera, "
                "640x480, 30 fps; see pneumarm render for other views)");
  cmd->callback([opt, &run] {
    run = [opt] {
      // SIGINT / SIGTERM stop the runs, the writing and gnuplot; the staging folder goes
      const config::InterruptionScope signals;
      experiment::ReproduceRequest request;
      request.options.experiments_dir = opt->experiments.empty()
                                            ? config::DataPath("config/experiments")
                                            : std::filesystem::path(opt->experiments);
      request.options.jobs = opt->jobs;
      request.options.seeds = opt->seeds;
      request.out = opt->out;
      request.robot_file = opt->robot;
      request.options.set = opt->set.Values();
      request.records = opt->set.Records(request.options.experiments_dir);
      if (opt->video) {
        request.outputs.push_back(render::ReproductionVideo(request.options.experiments_dir));
      }
      const experiment::ReproduceResult r = experiment::Reproduce(request);
      std::cout << r.report;
      if (r.rig) {
        std::cout << "\nWith " << opt->robot << ":\n" << r.rig_report << "\n" << r.comparison;
      }
      const std::size_t runs =
          r.nominal.specs.size() + (r.nominal.seeds.size() - 1) * r.nominal.paper_runs.size();
      std::printf("\n%zu runs of %g s simulated in %.1f s wall time; outputs in %s\n", runs,
                  r.nominal.specs.front().duration_s, r.nominal.wall_time_s, opt->out.c_str());
      return 0;
    };
  });
}

}  // namespace pneumarm::cli
