// pneumarm reproduce: the paper's eight experiments, Table 3 beside the paper's, Figs. 4-9.

#include <cstdio>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "output_options.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/experiment/reproduction.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/render/run_video.hpp"

namespace pneumarm::cli {

void RegisterReproduce(CLI::App& app, Runner& run) {
  struct Options {
    std::string out = "out/reproduce";
    std::string experiments;
    unsigned jobs = 0;
    bool video = false;
    std::string robot;
    // 10: the floor for a spread; the seed standard deviations of the Table 3
    // figures are 11-25 % of their means (docs/results.md), so one seed says little
    int seeds = 10;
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
  cmd->add_flag("--video", opt->video,
                "Also render DIR/variable_ppva.mp4, the variable-mass PPVA run (overview camera, "
                "640x480, 30 fps; see pneumarm render for other views)");
  cmd->callback([opt, &run] {
    run = [opt] {
      // SIGINT / SIGTERM stop the runs, the writing and gnuplot; the staging folder goes
      const config::InterruptionScope signals;
      experiment::ReproductionOptions options;
      options.experiments_dir = opt->experiments.empty() ? config::DataPath("config/experiments")
                                                         : std::filesystem::path(opt->experiments);
      options.jobs = opt->jobs;
      options.seeds = opt->seeds;
      const std::filesystem::path paper_file =
          config::DataPath(experiment::kPaperTable3RelativePath);
      const experiment::PaperTable3 paper = experiment::LoadPaperTable3(paper_file);
      // bad input is refused before the runs: the output folder (staged) and the video
      config::StagingDir out(opt->out, "--out", "reproduce", {options.experiments_dir, paper_file});
      const experiment::RunKey key{"variable", "ppva"};
      std::optional<sim::ArmModel> video_model;
      render::RenderOptions video;
      video.out = out.path() / "variable_ppva.mp4";
      if (opt->video) {
        const std::filesystem::path file = options.experiments_dir / "variable_ppva.yaml";
        const experiment::ExperimentSpec spec = experiment::LoadExperiment(file);
        if (spec.mass_case != key.mass_case ||
            experiment::ControllerName(spec.controller) != key.controller) {
          throw InputError(file.string() +
                           ": --video renders the variable-mass PPVA run, but "
                           "this file holds mass case '" +
                           spec.mass_case + "' with controller " +
                           experiment::ControllerName(spec.controller));
        }
        video_model.emplace(experiment::BuildArmModel(spec));
        render::CheckRenderOptions(video, *video_model, ".mp4");
      }
      std::optional<experiment::ReproductionOptions> rig_options;
      if (!opt->robot.empty()) {
        rig_options = options;
        rig_options->robot_file = opt->robot;
        // the profile is read, and each experiment's model built with it (refused if
        // they do not fit together), before any run; a refusal names the profile
        for (const std::string& f : rig_options->experiment_files) {
          experiment::ExperimentSpec probe =
              experiment::LoadExperiment(options.experiments_dir / f);
          try {
            experiment::ApplyRobotProfile(rig_options->robot_file, &probe);
            experiment::BuildArmModel(probe);
          } catch (const InputError& e) {
            const std::string what = e.what();
            if (what.rfind(opt->robot, 0) == 0) throw;  // it names the profile's key
            throw InputError("--robot " + opt->robot + ": the profile does not fit " +
                             (options.experiments_dir / f).string() + ": " + what);
          }
        }
      }
      const experiment::Reproduction r = experiment::RunReproduction(options);
      experiment::WriteReproduction(out.path(), r, paper);
      if (video_model) render::RenderVideo(video, r.logs.at(key), *video_model, key.controller);
      std::optional<experiment::Reproduction> rig;
      std::string comparison;
      if (rig_options) {
        rig = experiment::RunReproduction(*rig_options);
        experiment::WriteReproduction(out.path() / "rig", *rig, paper);
        // over the seeds: each figure's mean
        if (r.seeds.size() > 1) {
          comparison = "Each figure the mean over " + std::to_string(r.seeds.size()) +
                       " noise seeds (run seeds " + std::to_string(r.seeds.front()) + ".." +
                       std::to_string(r.seeds.back()) + "); max |u| the largest.\n";
        }
        comparison += experiment::FormatProfileComparison(
            experiment::MeanOverSeeds(r.paper_runs_by_seed),
            experiment::MeanOverSeeds(rig->paper_runs_by_seed), paper, {{"134", "ppva"}, {"134", "spva"}},
            std::filesystem::path(opt->robot).stem().string());
        config::WriteFileAtomically(out.path() / "profiles.txt", comparison);
      }
      config::ThrowIfInterrupted();
      out.Commit();
      std::cout << experiment::FormatReproductionReport(r, paper);
      if (rig) {
        std::cout << "\nWith " << opt->robot << ":\n"
                  << experiment::FormatReproductionReport(*rig, paper) << "\n";
        std::cout << comparison;
      }
      const std::size_t runs = r.specs.size() + (r.seeds.size() - 1) * r.paper_runs.size();
      std::printf("\n%zu runs of %g s simulated in %.1f s wall time; outputs in %s\n", runs,
                  r.specs.front().duration_s, r.wall_time_s, opt->out.c_str());
      return 0;
    };
  });
}

}  // namespace pneumarm::cli
