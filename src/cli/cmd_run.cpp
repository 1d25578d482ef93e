// pneumarm run: one experiment in simulation -> DIR/log.csv and DIR/metrics.json.

#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "output_options.hpp"
#include "set_option.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/experiment/metrics.hpp"
#include "pneumarm/experiment/runner.hpp"

namespace pneumarm::cli {

void RegisterRun(CLI::App& app, Runner& run) {
  struct Options {
    std::string experiment;
    std::string out;
    SetOption set;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run one experiment (YAML) in simulation: DIR/log.csv (one row per control period) and "
      "DIR/metrics.json; the same file run twice gives identical output");
  cmd->add_option("experiment", opt->experiment,
                  "Experiment file, e.g. config/experiments/variable_ppva.yaml")
      ->required();
  AddOutputOption(cmd, "--out", opt->out,
                  "Output folder: new, empty, or an earlier pneumarm output folder (replaced "
                  "when complete)")
      ->required();
  AddSetOption(cmd, opt->set);
  cmd->callback([opt, &run] {
    run = [opt] {
      // SIGINT / SIGTERM end the run with config::Interrupted; the staging folder goes
      const config::InterruptionScope signals;
      const experiment::ExperimentSpec spec =
          experiment::LoadExperiment(opt->experiment, opt->set.Values());
      // --out is checked (and staged) before the model is built or anything runs
      config::StagingDir out(opt->out, "--out", "run",
                             {spec.file, spec.robot_file, spec.model_file},
                             opt->set.Records(opt->experiment));
      const sim::ArmModel model = experiment::BuildArmModel(spec);
      const std::vector<io::LogRow> rows = experiment::RunExperiment(spec, model);
      const experiment::RunMetrics metrics = experiment::ComputeMetrics(rows, spec.joint1);
      experiment::WriteRunFiles(out.path(), rows, metrics);
      config::ThrowIfInterrupted();
      out.Commit();
      std::printf("%s (%s, mass case %s):", spec.name.c_str(),
                  experiment::ControllerName(spec.controller), spec.mass_case.c_str());
      // a reference without moves (or plateaus) has no tracking (or steady-state) error
      if (metrics.moves_used > 0) {
        std::printf(" tracking max %.2f mm, mean %.2f mm;", metrics.tracking_max_mm,
                    metrics.tracking_avg_mm);
      }
      if (metrics.plateaus_used > 0) {
        std::printf(" steady state max %.3f mm, mean %.3f mm;", metrics.steady_state_max_mm,
                    metrics.steady_state_avg_mm);
      }
      std::printf(" chattering %.1f V/s -> %s\n", metrics.chattering_v_per_s, opt->out.c_str());
      return 0;
    };
  });
}

}  // namespace pneumarm::cli
