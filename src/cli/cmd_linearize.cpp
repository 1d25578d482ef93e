// pneumarm linearize: the small-signal model from valve voltage to piston position,
// identified on the MuJoCo model with the pneumatic actuator, beside eq. 5.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/sim/linearization.hpp"
#include "pneumarm/sim/model.hpp"
#include "pneumarm/sim/pneumatic_actuator.hpp"
#include "pneumarm/spec/robot_profile.hpp"

namespace pneumarm::cli {
namespace {

struct LinearizeOptions {
  double mass_kg = 0.0;
  double command_v = 0.0;
  bool json = false;
  bool ideal = false;
  bool viscous = false;
  std::string model;
  std::string config;
};

nlohmann::ordered_json ModelJson(const control::LinearModel& m) {
  return {{"b0", m.b0}, {"a1", m.a1}, {"a2", m.a2}};
}

int RunLinearize(const LinearizeOptions& opt) {
  const std::string model_file =
      opt.model.empty() ? config::DataPath("mjcf/scene.xml").string() : opt.model;
  const std::string config_file =
      opt.config.empty() ? config::DataPath("config/robot.yaml").string() : opt.config;
  pneumatics::ActuatorParams params = spec::ReadRobotProfile(config_file).pneumatics;
  if (opt.ideal) params = sim::IdealisedParams(params);
  if (opt.viscous) params.friction.model = pneumatics::FrictionModel::kViscous;
  if (!(std::fabs(opt.command_v) <= params.valve.max_command_v)) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "--command: %g V is outside the valve's range of +-%g V (%s)",
                  opt.command_v, params.valve.max_command_v, config_file.c_str());
    throw InputError(msg);
  }

  sim::Model model = sim::Model::LoadXml(model_file);
  try {
    sim::WritePneumaticParams(model.mutable_get(), params);
  } catch (const InputError& e) {
    throw InputError(model_file + ": " + e.what());
  }
  sim::LinearizationOptions lin;
  lin.mass_kg = opt.mass_kg;
  lin.command_v = opt.command_v;
  const sim::Linearization r = sim::LinearizePiston(model.get(), lin);

  if (opt.json) {
    nlohmann::ordered_json out;
    out["identified"] = ModelJson(r.identified);
    out["eq5"] = ModelJson(r.eq5);
    out["mass_kg"] = opt.mass_kg;
    out["command_v"] = opt.command_v;
    out["plant"] = opt.ideal ? "ideal" : (opt.viscous ? "config, viscous friction" : "config");
    out["fit_relative_residual"] = r.fit_relative_residual;
    out["band_rad_per_s"] = {r.band_low_rad_per_s, r.band_high_rad_per_s};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("Small-signal model y/u = b0 / (s^3 + a2 s^2 + a1 s) of joint 1 at mid-stroke\n");
  std::printf("model %s, pneumatics %s%s%s\n", model_file.c_str(), config_file.c_str(),
              opt.ideal ? " (idealised: linear k_q flow, no dead zone, no leakage, "
                          "negligible dead volumes, viscous friction)"
                        : "",
              opt.viscous && !opt.ideal ? " (viscous friction only)" : "");
  std::printf(
      "m_E = %.2f kg, valve command %.3f V, fit band %.2f..%.2f rad/s, "
      "fit residual %.2e\n\n",
      opt.mass_kg, opt.command_v, r.band_low_rad_per_s, r.band_high_rad_per_s,
      r.fit_relative_residual);
  std::printf("%-4s %14s %14s %10s\n", "", "identified", "eq. 5", "ratio");
  const auto row = [](const char* name, double id, double eq) {
    std::printf("%-4s %14.6g %14.6g %10.4f\n", name, id, eq, eq != 0.0 ? id / eq : 0.0);
  };
  row("b0", r.identified.b0, r.eq5.b0);
  row("a1", r.identified.a1, r.eq5.a1);
  row("a2", r.identified.a2, r.eq5.a2);
  std::printf("\nb0 [m/(V s^3)], a1 [1/s^2], a2 [1/s]\n");
  return 0;
}

}  // namespace

void RegisterLinearize(CLI::App& app, Runner& run) {
  auto opt = std::make_shared<LinearizeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "linearize",
      "Identify b0, a1, a2 of the valve-voltage-to-piston-position model on the MuJoCo "
      "model around mid-stroke (chambers at P0) and compare them with eq. 5");
  cmd->add_option("--mass", opt->mass_kg,
                  "Equivalent mass m_E of joint 1 at the piston [kg], set through joint 1's "
                  "armature")
      ->required()
      ->check(Bounded(kMinMass_kg, kMaxMass_kg, "kg"));
  cmd->add_option("--command", opt->command_v,
                  "Valve command at the operating point [V] (0: centred, inside the dead zone; "
                  "within the valve's range, +-5 V in config/robot.yaml)");
  cmd->add_flag("--ideal", opt->ideal,
                "Use the plant eq. 5 describes: linear flow with k_q, no dead zone or leakage, "
                "negligible dead volumes, viscous friction, fast spool");
  cmd->add_flag("--viscous", opt->viscous, "Keep the configured valve but only viscous friction");
  cmd->add_option("--model", opt->model, "MJCF scene (default: mjcf/scene.xml)");
  cmd->add_option("--config", opt->config, "Robot parameters (default: config/robot.yaml)");
  cmd->add_flag("--json", opt->json,
                "Print {identified: {b0, a1, a2}, eq5: {b0, a1, a2}, ...} in SI units");
  cmd->callback([opt, &run] { run = [opt] { return RunLinearize(*opt); }; });
}

}  // namespace pneumarm::cli
