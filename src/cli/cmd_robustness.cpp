// pneumarm robustness: the frozen-time linear analysis of the SPVA and the PPVA over the
// true equivalent mass and the estimate errors -> DIR/robustness.json and heat maps.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "output_options.hpp"
#include "set_option.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/plot/gnuplot.hpp"
#include "pneumarm/sim/linearization.hpp"
#include "pneumarm/sweep/robustness_study.hpp"

namespace pneumarm::cli {
namespace {

namespace fs = std::filesystem;

struct RobustnessOptions {
  std::string out;
  std::string robot;
  std::string experiment;
  bool json = false;
  SetOption set;  // --set KEY=VALUE over the experiment (robot.<key>: the true plant's)
};

// the nearest grid index to `value`
std::size_t Nearest(const std::vector<double>& grid, double value) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < grid.size(); ++i) {
    if (std::abs(grid[i] - value) < std::abs(grid[best] - value)) best = i;
  }
  return best;
}

std::string Percent(const nlohmann::ordered_json& v, double scale, const char* unit) {
  if (v.is_null()) return "none";
  char text[48];
  std::snprintf(text, sizeof text, "%+.1f %s", v.get<double>() * scale, unit);
  return text;
}

void PrintSummary(const sweep::RobustnessStudy& study, const nlohmann::ordered_json& j) {
  const sweep::RobustnessSetup& s = study.setup;
  std::printf(
      "frozen-time loop: T = %.2f ms, delay %.2f ms, SPVA designed at %.1f kg, "
      "acceleration filter %.0f Hz\n",
      1e3 * s.controller.differentiator.period_s, 1e3 * s.delay_s, s.controller.nominal_mass_kg,
      s.controller.differentiator.acceleration_filter.cutoff_hz);
  std::printf("\nthe loop as configured (the controller's own model against this plant):\n");
  std::printf("  %8s  %-24s  %-24s\n", "m_E [kg]", "SPVA radius / damping",
              "PPVA radius / damping");
  for (double mass : {86.5, 134.0, 180.5}) {
    const std::size_t i = Nearest(s.masses_kg, mass);
    std::printf("  %8.1f  %10.6f / %-11.3f  %10.6f / %-11.3f\n", s.masses_kg[i],
                study.configured[0].spectral_radius[i], study.configured[0].damping[i],
                study.configured[1].spectral_radius[i], study.configured[1].damping[i]);
  }
  std::printf(
      "\nstability boundary nearest the nominal value over m_E %.0f-%.0f kg "
      "(spectral radius 1; none = stable over the whole range):\n",
      s.masses_kg.front(), s.masses_kg.back());
  std::printf("  %-17s %-5s %-12s %-12s %-10s %s\n", "parameter", "ctrl", "below", "above",
              "max radius", "min damping");
  for (const auto& m : j["maps"]) {
    const bool delay = m["parameter"] == "loop_delay";
    std::printf(
        "  %-17s %-5s %-12s %-12s %-10.6f %.3f\n", m["parameter"].get<std::string>().c_str(),
        m["controller"].get<std::string>().c_str(),
        Percent(m["boundary_below_nearest"], delay ? 1e3 : 100.0, delay ? "ms" : "%").c_str(),
        Percent(m["boundary_above_nearest"], delay ? 1e3 : 100.0, delay ? "ms" : "%").c_str(),
        m["max_spectral_radius"].get<double>(), m["min_damping"].get<double>());
  }
}

int RunRobustness(const RobustnessOptions& opt) {
  // everything that can be refused is refused before the work
  const fs::path experiment_file = opt.experiment.empty()
                                       ? config::DataPath("config/experiments/mass_180_5_ppva.yaml")
                                       : fs::path(opt.experiment);
  const experiment::KeyValues set = opt.set.Values();
  experiment::ExperimentSpec spec = experiment::LoadExperiment(experiment_file);
  if (!opt.robot.empty()) experiment::ApplyRobotProfile(opt.robot, &spec);
  // the values on the profile analysed (--robot's, else the experiment's), checked as
  // a run's are
  if (!set.values.empty()) {
    spec = experiment::WithValues(spec, set);
    experiment::CheckAgainstModel(spec);
  }
  if (spec.controller == experiment::ControllerKind::kOpenLoop) {
    throw InputError(experiment_file.string() +
                     ": controller.type: the robustness study needs "
                     "a PVA controller (spva or ppva), not open_loop");
  }
  plot::FindGnuplot();
  std::vector<fs::path> inputs{experiment_file, spec.robot_file};
  if (!opt.robot.empty()) inputs.emplace_back(opt.robot);
  config::StagingDir out(opt.out, "--out", "robustness", inputs,
                         opt.set.Records(experiment_file));
  // SIGINT / SIGTERM: the study ends, the staging folder goes and gnuplot is ended
  const config::InterruptionScope signals;

  control::PvaConfig controller = spec.pva;
  controller.differentiator.period_s = spec.control_period_s;
  sweep::RobustnessSetup setup = sweep::DefaultRobustnessSetup(
      sim::Eq5Params(spec.pneumatics), controller,
      // the loop sees the sum of the command and the sensor side's delays
      spec.pneumatics.loop_delay_s + spec.pneumatics.sensor_delay_s);
  setup.mass_estimate_scale = spec.mass_estimate_scale;
  const sweep::RobustnessStudy study = sweep::RunRobustnessStudy(setup);
  config::ThrowIfInterrupted();
  nlohmann::ordered_json j = sweep::RobustnessJson(study);
  j["experiment"] = experiment_file.string();
  j["robot"] = opt.robot.empty() ? spec.robot_file.string() : opt.robot;
  config::WriteFileAtomically(out.path() / "robustness.json", j.dump(1) + "\n");
  sweep::WriteRobustnessFigures(out.path(), study);
  out.Commit();
  if (opt.json) {
    std::cout << j.dump(1) << "\n";
  } else {
    PrintSummary(study, j);
    std::printf("\n-> %s/robustness.json, robustness_*.png\n", opt.out.c_str());
  }
  return 0;
}

}  // namespace

void RegisterRobustness(CLI::App& app, Runner& run) {
  auto opt = std::make_shared<RobustnessOptions>();
  CLI::App* cmd = app.add_subcommand(
      "robustness",
      "Frozen-time linear analysis of the SPVA and PPVA loops: closed-loop poles of the "
      "third-order plant in discrete time (zero-order hold, loop delay, the controller's "
      "differentiator and filters) over the true m_E 85-185 kg and estimate errors of +-50 % "
      "in m_E, k_q, P0, C_f (and loop delays 0-30 ms): DIR/robustness.json and "
      "DIR/robustness_<parameter>.png");
  AddOutputOption(cmd, "--out", opt->out, "Output folder (replaced when complete)")->required();
  cmd->add_option("--robot", opt->robot,
                  "Robot profile of the true plant (default: the experiment's, config/robot.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--experiment", opt->experiment,
                  "Experiment whose controller settings (SPVA design mass, poles, filters, period) "
                  "are analysed (default: config/experiments/mass_180_5_ppva.yaml)")
      ->check(CLI::ExistingFile);
  AddSetOption(cmd, opt->set);
  cmd->add_flag("--json", opt->json, "Print robustness.json instead of the summary");
  cmd->callback([opt, &run] { run = [opt] { return RunRobustness(*opt); }; });
}

}  // namespace pneumarm::cli
