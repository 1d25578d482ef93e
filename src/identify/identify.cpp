#include "pneumarm/identify/identify.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/config/worker_threads.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/sim/linearization.hpp"

namespace pneumarm::identify {
namespace {

namespace fs = std::filesystem;

// fit.csv: the (uniform) log fitted, the linear model's y and which part each row is in
std::string FitCsv(const LogSignals& log, const IdentifyReport& r) {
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

// piston_fit.csv: the log, the piston model's y and chamber pressures, the part
std::string PistonFitCsv(const LogSignals& log, const PistonReport& r) {
  std::string s = "t,u,y,y_model,p1,p1_model,p2,p2_model,part\n";
  char line[320];
  const PistonFit& f = r.fit;
  for (std::size_t k = 0; k < log.t_s.size(); ++k) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s\n",
                  log.t_s[k], log.u_v[k], log.y_m[k], f.predicted_y_m[k], log.p1_pa[k],
                  f.predicted_pa_pa[k], log.p2_pa[k], f.predicted_pb_pa[k],
                  k < f.fit_samples ? "fit" : "validation");
    s += line;
  }
  return s;
}

// the identified profile's prediction of the validation log beside the nominal
// profile's: appends the text's lines, returns the JSON's `validate`
nlohmann::ordered_json Validate(const IdentifyInputs& in, const IdentifyResult& r,
                                std::string* text) {
  const pneumatics::ActuatorParams& params = in.profile.pneumatics;
  const LogSignals& validate = *in.validate;
  const std::string& file = in.request.validate.string();
  nlohmann::ordered_json v;
  v["log"] = file;
  v["rows"] = validate.t_s.size();
  *text += "\nvalidation on " + file + " (each model's prediction, NRMSE):\n";
  char line[256];
  if (in.linear) {
    const LogSignals uniform = UniformLog(validate);
    const auto nrmse = [&](const control::LinearModel& m, double offset_v, int delay) {
      const std::vector<double> y = SimulateLinearModel(
          m, offset_v, {uniform.y_m.front(), 0.0, 0.0}, uniform.u_v, uniform.period_s, delay);
      return Nrmse(uniform.y_m, y, 0, y.size());
    };
    const double identified = nrmse(r.linear.linear.model, r.linear.linear.input_offset_v,
                                    r.linear.linear.input_delay_periods);
    v["linear"]["identified_nrmse_y"] = identified;
    std::snprintf(line, sizeof line, "  linear model: identified %.4f", identified);
    *text += line;
    if (in.validate_mass_kg > 0.0) {
      const double nominal =
          nrmse(control::Eq5(sim::Eq5Params(params), in.validate_mass_kg), 0.0, 0);
      v["linear"]["nominal_nrmse_y"] = nominal;
      std::snprintf(line, sizeof line, ", nominal (eq. 5 of the profile at %.1f kg) %.4f",
                    in.validate_mass_kg, nominal);
      *text += line;
    }
    *text += " (y, simulated from the log's start)\n";
  }
  if (in.piston) {
    PistonFitOptions o;
    o.segment_s = in.request.segment_s;
    const PistonPrediction identified =
        PredictPistonLog(validate, r.piston.fit.params, in.validate_mass_kg, o);
    const PistonPrediction nominal = PredictPistonLog(validate, params, in.validate_mass_kg, o);
    v["piston"] = {{"segments", identified.segments},
                   {"identified", {{"nrmse_y", identified.nrmse_y}, {"nrmse_p", identified.nrmse_p}}},
                   {"nominal", {{"nrmse_y", nominal.nrmse_y}, {"nrmse_p", nominal.nrmse_p}}}};
    std::snprintf(line, sizeof line,
                  "  piston model (%zu segments from the measured state): identified y %.4f, "
                  "p %.4f; nominal profile y %.4f, p %.4f\n",
                  identified.segments, identified.nrmse_y, identified.nrmse_p, nominal.nrmse_y,
                  nominal.nrmse_p);
    *text += line;
  }
  return v;
}

// names as a list of alternatives for a refusal: "a, b or c"
std::string AlternativesOf(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  }
  return s;
}

}  // namespace

void ApplyOptionalRequest(const std::vector<std::string>& names, PistonFitOptions* options) {
  for (const std::string& name : names) {
    if (name == "null_offset_v") {
      options->optional_null_offset = true;
    } else if (name == "polytropic_exponent") {
      options->optional_polytropic_exponent = true;
    } else if (name == "subsonic_index") {
      options->optional_subsonic_index = PistonFitOptions::Tried::kOn;
    } else if (name == "critical_pressure_ratio") {
      options->optional_critical_ratio = true;
    } else if (name == "leak_supply_scale" || name == "leak_exhaust_scale") {
      // the pair, on every log (by default where the fit stays above the threshold)
      options->optional_leaks = PistonFitOptions::Leaks::kAlways;
    } else if (name == "stribeck_velocity_m_per_s" || name == "stribeck_exponent") {
      options->friction_shape = true;  // the two tried together after the structure step
    } else if (name != "exhaust_edge_ratio") {
      // the names PistonOptionalUnknowns declares (a new one is listed with the rest)
      const std::vector<CalibrationUnknown> declared =
          PistonOptionalUnknowns(pneumatics::ActuatorParams{});
      std::vector<std::string> known;
      for (const CalibrationUnknown& u : declared) known.push_back(u.name);
      throw InputError("--optional: unknown optional unknown '" + name + "' (" +
                       AlternativesOf(known) + ")");
    }
  }
}

const std::vector<FrictionSourceChoice>& FrictionSources() {
  using Source = PistonFitOptions::FrictionSource;
  static const std::vector<FrictionSourceChoice> sources = {
      {"chain", Source::kChain, "fitted with the valve by the whole chain"},
      {"pressures", Source::kPressures,
       "a mechanical fit of the position driven by the measured chamber pressures, then held "
       "while the chain fits the valve and the delay"},
      {"pressures-start", Source::kPressuresStart,
       "the chain's fit of all six started from that mechanical fit"},
      {"auto", Source::kAuto,
       "the chain's where its fit describes the log, at most 3 x the noise floor, else "
       "pressures"},
      {kFrictionForceBalance, Source::kForceBalance,
       "where the force balance on the measured pressures pins C_f (the report's "
       "friction_shape_profile), F_c and C_f from it (with the profile's Stribeck curve where "
       "the force balance admits it, else its own best shape's where it sees the curve), held "
       "while the chain fits the valve, the breakaway and the delay; elsewhere the chain's"},
  };
  return sources;
}

std::string FrictionSourceName(PistonFitOptions::FrictionSource source) {
  for (const FrictionSourceChoice& c : FrictionSources()) {
    if (c.source == source) return c.name;
  }
  return "";
}

void ApplyFrictionSource(const std::string& name, PistonFitOptions* options) {
  std::vector<std::string> known;
  for (const FrictionSourceChoice& c : FrictionSources()) {
    if (c.name == name) {
      options->friction_from = c.source;
      return;
    }
    known.push_back(c.name);
  }
  throw InputError("--friction-from: expected " + AlternativesOf(known) + ", got '" + name + "'");
}

IdentifyInputs ReadIdentifyInputs(const IdentifyRequest& request) {
  const std::string& model = request.model;
  if (model != "linear" && model != "piston" && model != "both") {
    throw InputError("model: expected linear, piston or both, got '" + model + "'");
  }
  PistonFitOptions tried;
  ApplyOptionalRequest(request.optional, &tried);  // the names checked before any work
  ApplyFrictionSource(request.friction_from, &tried);
  // the piston fit's own choices mean nothing to the linear model: refused, not ignored
  const bool structure_asked = request.structure != PistonFitOptions{}.structure;
  if (model == "linear" &&
      (!request.optional.empty() || tried.friction_from != PistonFitOptions{}.friction_from ||
       structure_asked)) {
    throw InputError(std::string(!request.optional.empty() ? "--optional"
                                 : tried.friction_from != PistonFitOptions{}.friction_from
                                     ? "--friction-from"
                                     : "--structure") +
                     ": a choice of the piston model's fit, and --model linear fits eq. 4 alone "
                     "(use --model piston or both)");
  }
  IdentifyInputs in;
  in.request = request;
  in.linear = model != "piston";
  in.piston = model != "linear";
  in.profile_file =
      request.robot.empty() ? config::DataPath("config/robot.yaml") : request.robot;
  in.profile = spec::ReadRobotProfile(in.profile_file);
  const pneumatics::ActuatorParams& params = in.profile.pneumatics;
  in.log = ReadLogSignals(request.log);
  SignalRequirements req;
  req.saturation_v = params.valve.max_command_v;
  req.time_tolerance = request.time_tolerance;
  CheckLogSignals(in.log, req);
  // the log the identified model is validated on, checked as the fitted one
  in.validate_mass_kg = request.mass_kg;
  if (!request.validate.empty()) {
    in.validate = ReadLogSignals(request.validate);
    CheckLogSignals(*in.validate, req);
    if (in.piston && in.validate->p1_pa.empty()) {
      throw InputError(request.validate.string() +
                       ": the log has no columns 'p1' and 'p2': --validate with --model " +
                       model + " scores the piston model's pressures");
    }
    if (in.validate_mass_kg == 0.0 && (in.piston || !in.validate->mass_kg.empty())) {
      in.validate_mass_kg = LogMass_kg(*in.validate);
    }
  }
  if (in.piston) {
    if (in.log.p1_pa.empty()) {
      throw InputError(request.log.string() + ": the log has no columns 'p1' and 'p2': --model " +
                       model + " fits the piston model to the chamber pressures as well as to y");
    }
    in.mass_kg = request.mass_kg == 0.0 ? LogMass_kg(in.log) : request.mass_kg;
    // the profile the fit will write, tried on the base before the fit
    PistonReport trial;
    trial.profile_file = in.profile_file;
    trial.fit.params = params;
    trial.fit.unknowns = PistonUnknowns(params);
    trial.design_flow_gain_kg_per_s_v = params.valve.flow_gain_kg_per_s_v;
    trial.dead_zone_estimate_v = params.valve.dead_zone_fraction * params.valve.max_command_v;
    PistonProfileText(trial, in.profile);
  }
  return in;
}

IdentifyResult Identify(const IdentifyInputs& in) {
  const pneumatics::ActuatorParams& params = in.profile.pneumatics;
  IdentifyResult r;
  if (in.linear) {
    LinearFitOptions o;
    o.validation_fraction = in.request.validation_fraction;
    r.linear = IdentifyLinear(in.log, spec::Eq5Params(params), in.profile_file, o);
    r.linear.dead_zone_share =
        DeadZoneShare(UniformLog(in.log), params.valve, r.linear.linear.fit_samples);
  }
  if (in.piston) {
    PistonFitOptions o;
    o.validation_fraction = in.request.validation_fraction;
    o.segment_s = in.request.segment_s;
    o.threads = config::WorkerThreads(in.request.threads);
    ApplyOptionalRequest(in.request.optional, &o);
    ApplyFrictionSource(in.request.friction_from, &o);
    o.structure = in.request.structure;
    r.piston = IdentifyPiston(in.log, params, in.profile_file, in.mass_kg, o);
    r.profile_text = PistonProfileText(r.piston, in.profile);
  } else {
    r.profile_text = RobotFragment(r.linear);
  }
  if (in.linear && in.piston) {
    r.json["linear"] = ReportJson(r.linear);
    r.json["piston"] = PistonReportJson(r.piston);
    const ModelChoice choice = ChooseModel(r.linear, r.piston);
    r.json["recommended_model"] = {{"model", choice.model}, {"reason", choice.reason}};
    r.text = ReportText(r.linear) + "\n" + PistonReportText(r.piston) + "\nmodel to use: " +
             choice.model + ": " + choice.reason + "\n";
  } else if (in.linear) {
    r.json = ReportJson(r.linear);
    r.text = ReportText(r.linear);
  } else {
    r.json = PistonReportJson(r.piston);
    r.text = PistonReportText(r.piston);
  }
  if (in.validate) r.json["validate"] = Validate(in, r, &r.text);
  return r;
}

void WriteIdentifyFolder(const fs::path& dir, const IdentifyInputs& in, const IdentifyResult& r) {
  config::WriteFileAtomically(dir / "report.json", r.json.dump(2) + "\n");
  config::WriteFileAtomically(dir / "report.txt", r.text);
  config::WriteFileAtomically(dir / (in.piston ? "robot_profile.yaml" : "robot_fragment.yaml"),
                              r.profile_text);
  if (in.linear) {
    // the linear model was fitted on the log's uniform time base
    const LogSignals fitted = UniformLog(in.log);
    config::WriteFileAtomically(dir / "fit.csv", FitCsv(fitted, r.linear));
    WriteFitFigure(dir / "fit.png", fitted, r.linear);
  }
  if (in.piston) {
    config::WriteFileAtomically(dir / "piston_fit.csv", PistonFitCsv(in.log, r.piston));
    WritePistonFitFigure(dir / "piston_fit.png", in.log, r.piston);
    WritePistonDiagnostics(dir / "piston_diagnostics.png", in.log, r.piston);
  }
}

}  // namespace pneumarm::identify
