// pneumarm identify: the plant's linear model (eq. 4-5) from a run log, the physical
// values eq. 5 implies, the PVA gains at it, and a robot profile fragment; or (--model
// piston) the nonlinear piston model's valve, dead zone, friction and loop delay, and a
// whole robot profile with them.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "commands.hpp"
#include "output_options.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/config/input_file.hpp"
#include "pneumarm/config/output_target.hpp"
#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/identify/identify_report.hpp"
#include "pneumarm/plot/gnuplot.hpp"
#include "pneumarm/sim/linearization.hpp"
#include "pneumarm/spec/robot_profile.hpp"

namespace pneumarm::cli {
namespace {

namespace fs = std::filesystem;

struct IdentifyOptions {
  std::string log;
  std::string robot;
  std::string robot_out;
  std::string out;
  std::string validate;  // another log the identified profile predicts
  std::string model = "linear";
  double mass_kg = 0.0;  // 0: the log's mE_steiner
  double segment_s = 1.0;
  double validation_fraction = 0.25;
  double time_tolerance = identify::SignalRequirements{}.time_tolerance;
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

std::string PistonFitCsv(const identify::LogSignals& log, const identify::PistonReport& r) {
  std::string s = "t,u,y,y_model,p1,p1_model,p2,p2_model,part\n";
  char line[320];
  const identify::PistonFit& f = r.fit;
  for (std::size_t k = 0; k < log.t_s.size(); ++k) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s\n",
                  log.t_s[k], log.u_v[k], log.y_m[k], f.predicted_y_m[k], log.p1_pa[k],
                  f.predicted_pa_pa[k], log.p2_pa[k], f.predicted_pb_pa[k],
                  k < f.fit_samples ? "fit" : "validation");
    s += line;
  }
  return s;
}

int RunIdentify(const IdentifyOptions& opt) {
  // everything that can be refused is refused before the fit
  const fs::path profile =
      opt.robot.empty() ? config::DataPath("config/robot.yaml") : fs::path(opt.robot);
  const pneumatics::ActuatorParams params = spec::ReadRobotProfile(profile).pneumatics;
  identify::LogSignals log = identify::ReadLogSignals(opt.log);
  identify::SignalRequirements req;
  req.saturation_v = params.valve.max_command_v;
  req.time_tolerance = opt.time_tolerance;
  identify::CheckLogSignals(log, req);
  // the log the identified model is validated on, checked as the fitted one
  std::unique_ptr<identify::LogSignals> validate;
  double validate_mass_kg = opt.mass_kg;
  if (!opt.validate.empty()) {
    validate = std::make_unique<identify::LogSignals>(identify::ReadLogSignals(opt.validate));
    identify::CheckLogSignals(*validate, req);
    if (opt.model != "linear" && validate->p1_pa.empty()) {
      throw InputError(opt.validate + ": the log has no columns 'p1' and 'p2': --validate with "
                       "--model " + opt.model + " scores the piston model's pressures");
    }
    if (validate_mass_kg == 0.0 && (opt.model != "linear" || !validate->mass_kg.empty())) {
      validate_mass_kg = identify::LogMass_kg(*validate);
    }
  }
  if (!opt.robot_out.empty()) {
    // a fragment replaces only an earlier fragment, never a user's robot profile
    config::CheckOutput(OutputOf("identify", "--robot-out"), opt.robot_out);
    const fs::path parent = fs::path(opt.robot_out).parent_path();
    if (!parent.empty() && !fs::is_directory(parent)) {
      throw InputError("--robot-out " + opt.robot_out + ": the folder " + parent.string() +
                       " does not exist");
    }
  }
  const bool linear = opt.model != "piston";
  const bool piston = opt.model != "linear";
  double mass_kg = opt.mass_kg;
  spec::RobotProfile base_profile;
  if (piston) {
    if (log.p1_pa.empty()) {
      throw InputError(opt.log + ": the log has no columns 'p1' and 'p2': --model " + opt.model +
                       " fits the piston model to the chamber pressures as well as to y");
    }
    if (mass_kg == 0.0) mass_kg = identify::LogMass_kg(log);
    base_profile = spec::ReadRobotProfile(profile);
    // the profile the fit will write, tried on the base before the fit
    identify::PistonReport trial;
    trial.profile_file = profile;
    trial.fit.params = params;
    trial.fit.unknowns = identify::PistonUnknowns(params);
    trial.design_flow_gain_kg_per_s_v = params.valve.flow_gain_kg_per_s_v;
    trial.dead_zone_estimate_v = params.valve.dead_zone_fraction * params.valve.max_command_v;
    identify::PistonProfileText(trial, base_profile);
  }
  std::unique_ptr<config::StagingDir> out;
  if (!opt.out.empty()) {
    plot::FindGnuplot();
    out = std::make_unique<config::StagingDir>(
        opt.out, "--out", "identify", std::vector<std::filesystem::path>{opt.log, profile});
  }
  identify::IdentifyReport report;
  if (linear) {
    identify::LinearFitOptions fit_options;
    fit_options.validation_fraction = opt.validation_fraction;
    report = identify::IdentifyLinear(log, spec::Eq5Params(params), profile, fit_options);
    report.dead_zone_share =
        identify::DeadZoneShare(identify::UniformLog(log), params.valve, report.linear.fit_samples);
  }
  identify::PistonReport piston_report;
  std::string profile_text;
  if (piston) {
    identify::PistonFitOptions fit_options;
    fit_options.validation_fraction = opt.validation_fraction;
    fit_options.segment_s = opt.segment_s;
    fit_options.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    piston_report = identify::IdentifyPiston(log, params, profile, mass_kg, fit_options);
    profile_text = identify::PistonProfileText(piston_report, base_profile);
  }
  // the profile written: the piston model's whole profile, or the linear fragment
  const std::string robot_text = piston ? profile_text : RobotFragment(report);
  nlohmann::ordered_json json;
  std::string text;
  if (linear && piston) {
    json["linear"] = ReportJson(report);
    json["piston"] = PistonReportJson(piston_report);
    const identify::ModelChoice choice = identify::ChooseModel(report, piston_report);
    json["recommended_model"] = {{"model", choice.model}, {"reason", choice.reason}};
    text = ReportText(report) + "\n" + PistonReportText(piston_report) + "\nmodel to use: " +
           choice.model + ": " + choice.reason + "\n";
  } else if (linear) {
    json = ReportJson(report);
    text = ReportText(report);
  } else {
    json = PistonReportJson(piston_report);
    text = PistonReportText(piston_report);
  }

  if (validate) {
    // the identified profile's prediction of the other log beside the nominal profile's
    nlohmann::ordered_json v;
    v["log"] = opt.validate;
    v["rows"] = validate->t_s.size();
    text += "\nvalidation on " + opt.validate + " (each model's prediction, NRMSE):\n";
    char line[256];
    if (linear) {
      const identify::LogSignals uniform = identify::UniformLog(*validate);
      const auto nrmse = [&](const control::LinearModel& m, double offset_v, int delay) {
        const std::vector<double> y = identify::SimulateLinearModel(
            m, offset_v, {uniform.y_m.front(), 0.0, 0.0}, uniform.u_v, uniform.period_s, delay);
        return identify::Nrmse(uniform.y_m, y, 0, y.size());
      };
      const double identified = nrmse(report.linear.model, report.linear.input_offset_v,
                                      report.linear.input_delay_periods);
      v["linear"]["identified_nrmse_y"] = identified;
      std::snprintf(line, sizeof line, "  linear model: identified %.4f", identified);
      text += line;
      if (validate_mass_kg > 0.0) {
        const double nominal = nrmse(control::Eq5(sim::Eq5Params(params), validate_mass_kg), 0.0, 0);
        v["linear"]["nominal_nrmse_y"] = nominal;
        std::snprintf(line, sizeof line, ", nominal (eq. 5 of the profile at %.1f kg) %.4f",
                      validate_mass_kg, nominal);
        text += line;
      }
      text += " (y, simulated from the log's start)\n";
    }
    if (piston) {
      identify::PistonFitOptions o;
      o.segment_s = opt.segment_s;
      const identify::PistonPrediction identified =
          identify::PredictPistonLog(*validate, piston_report.fit.params, validate_mass_kg, o);
      const identify::PistonPrediction nominal =
          identify::PredictPistonLog(*validate, params, validate_mass_kg, o);
      v["piston"] = {{"segments", identified.segments},
                     {"identified", {{"nrmse_y", identified.nrmse_y}, {"nrmse_p", identified.nrmse_p}}},
                     {"nominal", {{"nrmse_y", nominal.nrmse_y}, {"nrmse_p", nominal.nrmse_p}}}};
      std::snprintf(line, sizeof line,
                    "  piston model (%zu segments from the measured state): identified y %.4f, "
                    "p %.4f; nominal profile y %.4f, p %.4f\n",
                    identified.segments, identified.nrmse_y, identified.nrmse_p, nominal.nrmse_y,
                    nominal.nrmse_p);
      text += line;
    }
    json["validate"] = v;
  }
  if (out) {
    config::WriteFileAtomically(out->path() / "report.json", json.dump(2) + "\n");
    config::WriteFileAtomically(out->path() / "report.txt", text);
    const char* profile_name = piston ? "robot_profile.yaml" : "robot_fragment.yaml";
    config::WriteFileAtomically(out->path() / profile_name, robot_text);
    if (linear) {
      // the linear model was fitted on the log's uniform time base
      const identify::LogSignals fitted = identify::UniformLog(log);
      config::WriteFileAtomically(out->path() / "fit.csv", FitCsv(fitted, report));
      identify::WriteFitFigure(out->path() / "fit.png", fitted, report);
    }
    if (piston) {
      config::WriteFileAtomically(out->path() / "piston_fit.csv", PistonFitCsv(log, piston_report));
      identify::WritePistonFitFigure(out->path() / "piston_fit.png", log, piston_report);
      identify::WritePistonDiagnostics(out->path() / "piston_diagnostics.png", log, piston_report);
    }
    out->Commit();
  }
  if (!opt.robot_out.empty()) config::WriteFileAtomically(opt.robot_out, robot_text);
  if (opt.json) {
    std::cout << json.dump(2) << "\n";
  } else {
    std::cout << text;
  }
  return 0;
}

}  // namespace

void RegisterIdentify(CLI::App& app, Runner& run) {
  auto opt = std::make_shared<IdentifyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Identify b0, a1, a2 of eq. 4 from a run log (output-error fit from u to y), the m_E, "
      "k_q and C_f eq. 5 implies, and the PVA gains at the identified model; or (--model "
      "piston) the valve, dead zone, friction and loop delay of the piston model");
  cmd->add_option("log", opt->log, "Log with columns t [s], u [V], y [m] (log.csv of run or deploy)")
      ->required();
  cmd->add_option("--robot", opt->robot,
                  "Robot profile giving A, V, P0, r, R, T and the valve range (default: "
                  "config/robot.yaml)");
  AddOutputOption(cmd, "--robot-out", opt->robot_out,
                  "Write a robot profile fragment (YAML, with comments on the log, method and "
                  "fit); with --model piston or both a whole profile (--robot's with the "
                  "estimates and a controller_design section)");
  AddOutputOption(cmd, "--out", opt->out,
                  "Output folder: report.json, report.txt, robot_fragment.yaml (piston: "
                  "robot_profile.yaml), fit.csv, fit.png (piston: piston_fit.csv, "
                  "piston_fit.png, piston_diagnostics.png) (created; replaced when complete)");
  cmd->add_option("--validate", opt->validate,
                  "Another log (same columns) the identified model predicts, beside the "
                  "nominal --robot profile's prediction (NRMSE of y, and of p1, p2 for the "
                  "piston model)");
  cmd->add_option("--model", opt->model,
                  "linear: eq. 4 by output error; piston: the nonlinear piston model (valve flow "
                  "gain, dead zone per side, Coulomb, static and viscous friction, loop delay; "
                  "needs p1, p2); both")
      ->check(CLI::IsMember({"linear", "piston", "both"}))
      ->capture_default_str();
  cmd->add_option("--mass", opt->mass_kg,
                  "Equivalent mass [kg] the piston model is simulated with (default: the mean of "
                  "the log's mE_steiner)")
      ->check(CLI::Range(1.0, 10000.0));
  cmd->add_option("--segment", opt->segment_s,
                  "Length [s] of the segments the piston model is simulated over, each from the "
                  "state measured at its start")
      ->check(CLI::Range(0.1, 10.0))
      ->capture_default_str();
  cmd->add_option("--validation-fraction", opt->validation_fraction,
                  "Last part of the log kept out of the fit to validate it")
      ->check(CLI::Range(0.05, 0.5));
  cmd->add_option("--time-tolerance", opt->time_tolerance,
                  "Largest |dt - period| / period of a step of the log's time that is one "
                  "sample: a longer step is a gap (the log is split there, no segment crosses "
                  "it), a shorter one is refused; the piston model runs on the actual times, "
                  "the linear model on the longest piece resampled")
      ->check(CLI::Range(1e-6, 0.5))
      ->capture_default_str();
  cmd->add_flag("--json", opt->json, "Print the report as JSON (SI units)");
  cmd->callback([opt, &run] {
    run = NamingFlags({{"mass_kg", "--mass"}}, [opt] { return RunIdentify(*opt); });
  });
}

}  // namespace pneumarm::cli
