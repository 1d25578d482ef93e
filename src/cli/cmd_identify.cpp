// pneumarm identify: the plant's linear model (eq. 4-5) from a run log, the physical
// values eq. 5 implies, the PVA gains at it, and a robot profile fragment; or (--model
// piston) the nonlinear piston model's valve, dead zone, friction and loop delay, and a
// whole robot profile with them.

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "output_options.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/config/output_target.hpp"
#include "pneumarm/identify/identify.hpp"
#include "pneumarm/plot/gnuplot.hpp"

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
  std::vector<std::string> optional;  // optional unknowns tried beside the default
  // the piston fit's friction: a name of identify::FrictionSources()
  std::string friction_from = identify::IdentifyRequest{}.friction_from;
  // the piston fit's structure chosen from the log: on or off
  std::string structure = identify::PistonFitOptions{}.structure ? "on" : "off";
  bool json = false;
};

int RunIdentify(const IdentifyOptions& opt) {
  identify::IdentifyRequest request;
  request.log = opt.log;
  request.robot = opt.robot;
  request.validate = opt.validate;
  request.model = opt.model;
  request.mass_kg = opt.mass_kg;
  request.segment_s = opt.segment_s;
  request.validation_fraction = opt.validation_fraction;
  request.time_tolerance = opt.time_tolerance;
  request.optional = opt.optional;
  request.friction_from = opt.friction_from;
  request.structure = opt.structure == "on";
  // everything that can be refused is refused before the fit: the inputs, then the outputs
  const identify::IdentifyInputs inputs = identify::ReadIdentifyInputs(request);
  if (!opt.robot_out.empty()) {
    // a fragment replaces only an earlier fragment, never a user's robot profile
    config::CheckOutput(OutputOf("identify", "--robot-out"), opt.robot_out);
    const fs::path parent = fs::path(opt.robot_out).parent_path();
    if (!parent.empty() && !fs::is_directory(parent)) {
      throw InputError("--robot-out " + opt.robot_out + ": the folder " + parent.string() +
                       " does not exist");
    }
  }
  std::unique_ptr<config::StagingDir> out;
  if (!opt.out.empty()) {
    plot::FindGnuplot();
    out = std::make_unique<config::StagingDir>(
        opt.out, "--out", "identify",
        std::vector<std::filesystem::path>{opt.log, inputs.profile_file});
  }
  const identify::IdentifyResult result = identify::Identify(inputs);
  if (out) {
    identify::WriteIdentifyFolder(out->path(), inputs, result);
    out->Commit();
  }
  if (!opt.robot_out.empty()) config::WriteFileAtomically(opt.robot_out, result.profile_text);
  if (opt.json) {
    std::cout << result.json.dump(2) << "\n";
  } else {
    std::cout << result.text;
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
  cmd->add_option("--optional", opt->optional,
                  "With --model piston or both: optional unknowns tried beside the exhaust "
                  "edges' ratio, each kept where its 95 % interval excludes the --robot "
                  "profile's value: null_offset_v, polytropic_exponent (the polytropic model's), "
                  "subsonic_index (ISO 6358's m, by default tried only where the fit without it "
                  "is above 3 x the noise floor; named: always), critical_pressure_ratio "
                  "(ISO 6358's b), leak_supply_scale, leak_exhaust_scale (either tries both on "
                  "every log; by default they are tried where the fit stays above 3 x the noise "
                  "floor), stribeck_velocity_m_per_s or stribeck_exponent (the Stribeck curve's "
                  "velocity and shape, both, tried after the structure step where the fit stays "
                  "above 3 x the noise floor) (comma-separated)")
      ->delimiter(',');
  std::string friction_help = "With --model piston or both: where the friction comes from:";
  std::vector<std::string> friction_names;
  for (const identify::FrictionSourceChoice& c : identify::FrictionSources()) {
    friction_help +=
        std::string(friction_names.empty() ? " " : "; ") + c.name + " (" + c.help + ")";
    friction_names.push_back(c.name);
  }
  cmd->add_option("--friction-from", opt->friction_from, friction_help)
      ->check(CLI::IsMember(friction_names))
      ->capture_default_str();
  cmd->add_option("--structure", opt->structure,
                  "With --model piston or both: the model's structure chosen from the log: the "
                  "chambers' gas (polytropic, energy balance) and the spool's order (first, "
                  "second with its bandwidth fitted) other than the --robot profile's, tried "
                  "where the fit in the profile's stays above 3 x the noise floor, each by one "
                  "fit from its end, kept where its cost falls by what a BIC over the segments "
                  "asks and its fit leaves no unknown on a bound that is no physical limit "
                  "(F_c at 0.5 N refuses it; F_s - F_c = 0 or a leak of 0 does not)")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  cmd->add_flag("--json", opt->json, "Print the report as JSON (SI units)");
  cmd->callback([opt, &run] {
    run = NamingFlags({{"mass_kg", "--mass"}}, [opt] { return RunIdentify(*opt); });
  });
}

}  // namespace pneumarm::cli
