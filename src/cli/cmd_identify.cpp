// pneumarm identify: the plant's linear model (eq. 4-5) from a run log, the physical
// values eq. 5 implies, the PVA gains at it, and a robot profile fragment.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/output_target.hpp"
#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/config/input_error.hpp"
#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/experiment/plots.hpp"
#include "pneumarm/identify/identify_report.hpp"
#include "pneumarm/sim/linearization.hpp"
#include "pneumarm/sim/robot_config.hpp"

namespace pneumarm::cli {
namespace {

namespace fs = std::filesystem;

struct IdentifyOptions {
  std::string log;
  std::string robot;
  std::string robot_out;
  std::string out;
  double validation_fraction = 0.25;
  bool json = false;
};

std::string FitCsv(const identify::LogSignals& log, const identify::IdentifyReport& r) {
  std::string s = "t,u,y,y_model,part\n";
  char line[160];
  for (std::size_t k = 0; k < log.t_s.size(); ++k) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%s\n", log.t_s[k], log.u_v[k],
                  log.y_m[k], r.linear.predicted_y_m[k],
                  k < r.linear.fit_samples ? "fit" : "validation");
    s += line;
  }
  return s;
}

int RunIdentify(const IdentifyOptions& opt) {
  // everything that can be refused is refused before the fit
  const fs::path profile =
      opt.robot.empty() ? config::DataPath("config/robot.yaml") : fs::path(opt.robot);
  config::YamlSection root = config::YamlSection::LoadFile(profile);
  config::YamlSection section = root.Section("pneumatics");
  const pneumatics::ActuatorParams params = sim::ReadPneumatics(section);
  identify::LogSignals log = identify::ReadLogSignals(opt.log);
  identify::SignalRequirements req;
  req.saturation_v = params.valve.max_command_v;
  identify::CheckLogSignals(log, req);
  if (!opt.robot_out.empty()) {
    // a fragment replaces only an earlier fragment, never a user's robot profile
    static const config::OutputFileKind kFragment{
        "a robot profile fragment of pneumarm identify", 0,
        "# Robot profile fragment written by `pneumarm identify`."};
    config::CheckOutputFile("--robot-out", opt.robot_out, kFragment);
    const fs::path parent = fs::path(opt.robot_out).parent_path();
    if (!parent.empty() && !fs::is_directory(parent)) {
      throw InputError("--robot-out " + opt.robot_out + ": the folder " + parent.string() +
                       " does not exist");
    }
  }
  std::unique_ptr<config::StagingDir> out;
  if (!opt.out.empty()) {
    experiment::FindGnuplot();
    out = std::make_unique<config::StagingDir>(
        opt.out, "identify", std::vector<std::filesystem::path>{opt.log, profile});
  }
  identify::LinearFitOptions fit_options;
  fit_options.validation_fraction = opt.validation_fraction;
  const identify::IdentifyReport report =
      identify::IdentifyLinear(log, sim::Eq5Params(params), profile, fit_options);

  if (out) {
    config::WriteFileAtomically(out->path() / "report.json", ReportJson(report).dump(2) + "\n");
    config::WriteFileAtomically(out->path() / "report.txt", ReportText(report));
    config::WriteFileAtomically(out->path() / "robot_fragment.yaml", RobotFragment(report));
    config::WriteFileAtomically(out->path() / "fit.csv", FitCsv(log, report));
    identify::WriteFitFigure(out->path() / "fit.png", log, report);
    out->Commit();
  }
  if (!opt.robot_out.empty()) config::WriteFileAtomically(opt.robot_out, RobotFragment(report));
  if (opt.json) {
    std::cout << ReportJson(report).dump(2) << "\n";
  } else {
    std::cout << ReportText(report);
  }
  return 0;
}

}  // namespace

void RegisterIdentify(CLI::App& app, Runner& run) {
  auto opt = std::make_shared<IdentifyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Identify b0, a1, a2 of eq. 4 from a run log (output-error fit from u to y), the m_E, "
      "k_q and C_f eq. 5 implies, and the PVA gains at the identified model");
  cmd->add_option("log", opt->log, "Log with columns t [s], u [V], y [m] (log.csv of run or deploy)")
      ->required();
  cmd->add_option("--robot", opt->robot,
                  "Robot profile giving A, V, P0, r, R, T and the valve range (default: "
                  "config/robot.yaml)");
  cmd->add_option("--robot-out", opt->robot_out,
                  "Write a robot profile fragment (YAML, with comments on the log, method and fit)");
  cmd->add_option("--out", opt->out,
                  "Output folder: report.json, report.txt, robot_fragment.yaml, fit.csv, fit.png "
                  "(created; replaced when complete)");
  cmd->add_option("--validation-fraction", opt->validation_fraction,
                  "Last part of the log kept out of the fit to validate it")
      ->check(CLI::Range(0.05, 0.5));
  cmd->add_flag("--json", opt->json, "Print the report as JSON (SI units)");
  cmd->callback([opt, &run] { run = [opt] { return RunIdentify(*opt); }; });
}

}  // namespace pneumarm::cli
