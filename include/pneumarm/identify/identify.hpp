#pragma once
// `pneumarm identify` as one library sequence, for every front end (the command line,
// the Python package): the request's inputs read and checked (everything that can be
// refused is refused before any fit), the linear and/or the piston model fitted, the
// report (JSON and text), the robot profile written from it, the identified model's
// prediction of another log, and the --out folder's files.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pneumarm/identify/identify_report.hpp"
#include "pneumarm/identify/log_signals.hpp"
#include "pneumarm/spec/robot_profile.hpp"

namespace pneumarm::identify {

// the piston fit's friction sources (PistonFitOptions::FrictionSource), each declared
// once with the name the command line and the request take and its help text
struct FrictionSourceChoice {
  const char* name;
  PistonFitOptions::FrictionSource source;
  const char* help;
};
const std::vector<FrictionSourceChoice>& FrictionSources();
// a source's name in FrictionSources()
std::string FrictionSourceName(PistonFitOptions::FrictionSource source);

// what is identified from which log
struct IdentifyRequest {
  std::filesystem::path log;       // log.csv of run or deploy
  std::filesystem::path robot;     // the base profile; empty: config/robot.yaml
  std::filesystem::path validate;  // another log the identified model predicts; empty: none
  std::string model = "linear";    // "linear", "piston" or "both"
  double mass_kg = 0.0;            // the piston model's equivalent mass [kg]; 0: the log's
  double segment_s = 1.0;          // the piston model's simulated segments [s]
  double validation_fraction = 0.25;  // last part of the log kept out of the fit [-]
  double time_tolerance = SignalRequirements{}.time_tolerance;  // [-]
  int threads = 0;                 // the piston fit's threads; 0: one per core
  // the piston fit's optional unknowns tried beside the default ones (names of
  // PistonOptionalUnknowns; docs/identify.md)
  std::vector<std::string> optional;
  // where the piston fit's friction comes from: a name of FrictionSources()
  // (PistonFitOptions::friction_from), the fit's default by default
  std::string friction_from = FrictionSourceName(PistonFitOptions{}.friction_from);
  // whether the piston fit chooses the model's structure from the log
  // (PistonFitOptions::structure; the command's --structure on|off)
  bool structure = PistonFitOptions{}.structure;
};

// a request's inputs, read and checked
struct IdentifyInputs {
  IdentifyRequest request;
  std::filesystem::path profile_file;  // the base profile, resolved
  spec::RobotProfile profile;
  LogSignals log;
  std::optional<LogSignals> validate;
  bool linear = true;            // the linear model is fitted
  bool piston = false;           // the piston model is fitted
  double mass_kg = 0.0;          // the piston model's mass [kg] (0 without it)
  double validate_mass_kg = 0.0;  // the mass the validation log is predicted at [kg]; 0: none
};

// sets the options' switches of the optional unknowns `names` (PistonOptionalUnknowns'
// names; exhaust_edge_ratio is always tried, the leaks where the fit stays above the
// noise floor's threshold: either leak's name tries both on every log); throws InputError
// for another name
void ApplyOptionalRequest(const std::vector<std::string>& names, PistonFitOptions* options);
// sets options->friction_from from its name (FrictionSources()); throws InputError for
// another
void ApplyFrictionSource(const std::string& name, PistonFitOptions* options);

// reads the profile and the logs and checks them (the log's time base and saturation,
// the chamber pressures the piston model needs, the profile the piston fit will write);
// throws InputError naming the file and what is wrong
IdentifyInputs ReadIdentifyInputs(const IdentifyRequest& request);

// what identify gives
struct IdentifyResult {
  IdentifyReport linear;          // with inputs.linear
  PistonReport piston;            // with inputs.piston
  nlohmann::ordered_json json;    // --json: the report (with `both`, the two and the
                                  // recommended model; with a validation log, `validate`)
  std::string text;               // the report as printed
  std::string profile_text;       // --robot-out: the piston model's whole profile, or the
                                  // linear fragment
};

// fits the model(s) of `inputs` and predicts the validation log
IdentifyResult Identify(const IdentifyInputs& inputs);

// writes into `dir`: report.json, report.txt, robot_fragment.yaml (piston, both:
// robot_profile.yaml), fit.csv and fit.png (linear), piston_fit.csv, piston_fit.png and
// piston_diagnostics.png (piston)
void WriteIdentifyFolder(const std::filesystem::path& dir, const IdentifyInputs& inputs,
                         const IdentifyResult& result);

}  // namespace pneumarm::identify
