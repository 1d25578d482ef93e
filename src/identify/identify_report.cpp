#include "pneumarm/identify/identify_report.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <string>

#include "pneumarm/input_error.hpp"

#include "pneumarm/experiment/plots.hpp"
#include "pneumarm/identify/calibration.hpp"
#include "pneumarm/sim/linearization.hpp"

namespace pneumarm::identify {
namespace {

std::string Printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Printf(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

nlohmann::ordered_json ModelJson(const control::LinearModel& m) {
  return {{"b0_m_per_v_s3", m.b0}, {"a1_per_s2", m.a1}, {"a2_per_s", m.a2}};
}

}  // namespace

IdentifyReport IdentifyLinear(const LogSignals& log, const control::PlantModelParams& eq5_params,
                              const std::filesystem::path& profile_file,
                              const LinearFitOptions& options) {
  IdentifyReport r;
  r.log_file = log.file;
  r.profile_file = profile_file;
  r.rows = log.t_s.size();
  r.period_s = log.period_s;
  r.duration_s = log.t_s.back() - log.t_s.front();
  r.linear = FitLinearModel(log, options);
  r.eq5_params = eq5_params;
  r.implied = ImpliedByEq5(eq5_params, r.linear.model);
  r.gains = control::GainsFromModel(r.linear.model, control::DesignCoefficients(r.poles));
  return r;
}

nlohmann::ordered_json ReportJson(const IdentifyReport& r) {
  nlohmann::ordered_json j;
  j["log"] = r.log_file.string();
  j["rows"] = r.rows;
  j["period_s"] = r.period_s;
  j["duration_s"] = r.duration_s;
  j["method"] = "output-error fit of b0 / (s^3 + a2 s^2 + a1 s), zero-order-hold input, Ceres "
                "Levenberg-Marquardt from a state-variable-filter least-squares start";
  j["linear_model"] = ModelJson(r.linear.model);
  j["linear_model_std_error"] = ModelJson(r.linear.std_error);
  j["start_estimate"] = ModelJson(r.linear.initial);
  j["input_offset_v"] = r.linear.input_offset_v;
  j["input_delay_periods"] = r.linear.input_delay_periods;
  j["input_delay_s"] = r.linear.input_delay_periods * r.period_s;
  j["fit_rows"] = r.linear.fit_samples;
  j["nrmse_fit"] = r.linear.nrmse_fit;
  j["nrmse_validation"] = r.linear.nrmse_validation;
  j["converged"] = r.linear.converged;
  j["iterations"] = r.linear.iterations;
  j["profile"] = r.profile_file.string();
  j["implied"] = {{"equivalent_mass_kg", r.implied.mass_kg},
                  {"flow_gain_kg_per_s_v", r.implied.flow_gain_kg_per_s_v},
                  {"viscous_n_s_per_m", r.implied.viscous_n_s_per_m}};
  j["pva_gains"] = {{"kp_v_per_m", r.gains.kp},
                    {"kv_v_s_per_m", r.gains.kv},
                    {"ka_v_s2_per_m", r.gains.ka}};
  return j;
}

std::string ReportText(const IdentifyReport& r) {
  const LinearFit& f = r.linear;
  std::string s;
  s += Printf("log %s: %zu rows at %.4g ms, %.2f s; fitted on the first %zu rows, the rest held out\n",
              r.log_file.c_str(), r.rows, r.period_s * 1e3, r.duration_s, f.fit_samples);
  s += "model y/u = b0 / (s^3 + a2 s^2 + a1 s), output-error fit (Ceres)\n";
  s += Printf("  b0 = %.5g +- %.2g m/(V s^3)\n", f.model.b0, 1.96 * f.std_error.b0);
  s += Printf("  a1 = %.5g +- %.2g 1/s^2\n", f.model.a1, 1.96 * f.std_error.a1);
  s += Printf("  a2 = %.5g +- %.2g 1/s\n", f.model.a2, 1.96 * f.std_error.a2);
  s += Printf("  (95 %% intervals from the covariance; input offset %.4g V; input delay %d "
              "periods, %.4g ms; %s after %d iterations)\n",
              f.input_offset_v, f.input_delay_periods, f.input_delay_periods * r.period_s * 1e3,
              f.converged ? "converged" : "NOT converged", f.iterations);
  s += Printf("  NRMSE of y: fit %.4f, validation %.4f\n", f.nrmse_fit, f.nrmse_validation);
  if (f.nrmse_validation > kPoorFitNrmse) {
    s += Printf("  warning: validation NRMSE above %.2f: the linear model explains this log poorly "
                "(dead zone, dry friction or a stroke end dominate it)\n",
                kPoorFitNrmse);
  }
  s += Printf("eq. 5 with A, V, P0, r, R, T of %s implies\n", r.profile_file.c_str());
  s += Printf("  m_E = %.2f kg, k_q = %.4g kg/(s V), C_f = %.4g N s/m\n", r.implied.mass_kg,
              r.implied.flow_gain_kg_per_s_v, r.implied.viscous_n_s_per_m);
  s += Printf("PVA gains at this model (eq. 12, zeta %.2f, ts %.2f s, third pole x%.0f)\n",
              r.poles.damping_ratio, r.poles.settling_time_s, r.poles.third_pole_ratio);
  s += Printf("  kp = %.4g V/m, kv = %.4g V s/m, ka = %.4g V s^2/m\n", r.gains.kp, r.gains.kv,
              r.gains.ka);
  return s;
}

std::string RobotFragment(const IdentifyReport& r) {
  const LinearFit& f = r.linear;
  std::string s;
  s += "# Robot profile fragment written by `pneumarm identify`.\n";
  s += Printf("# log: %s (%zu rows at %.4g ms, %.2f s)\n", r.log_file.c_str(), r.rows,
              r.period_s * 1e3, r.duration_s);
  s += "# method: output-error fit of eq. 4, b0 / (s^3 + a2 s^2 + a1 s), from u to y\n";
  s += "#   (Ceres Levenberg-Marquardt, state-variable-filter start), then eq. 5 inverted\n";
  s += Printf("#   with A, V, P0, r, R, T of %s\n", r.profile_file.c_str());
  s += Printf("# model: b0 = %.5g +- %.2g m/(V s^3), a1 = %.5g +- %.2g 1/s^2, "
              "a2 = %.5g +- %.2g 1/s (95 %%)\n",
              f.model.b0, 1.96 * f.std_error.b0, f.model.a1, 1.96 * f.std_error.a1, f.model.a2,
              1.96 * f.std_error.a2);
  s += Printf("# fit: NRMSE %.4f on the first %zu rows, %.4f on the %zu held-out rows\n",
              f.nrmse_fit, f.fit_samples, f.nrmse_validation, r.rows - f.fit_samples);
  s += Printf("# implied equivalent mass m_E = %.2f kg (eq. 5's a1); input delay %d periods "
              "(%.4g ms) beyond the zero-order hold\n",
              r.implied.mass_kg, f.input_delay_periods, f.input_delay_periods * r.period_s * 1e3);
  s += "pneumatics:\n";
  s += "  valve:\n";
  s += Printf("    flow_gain_kg_per_s_v: %.6g   # k_q = b0 m_E V / (4 A r R T)\n",
              r.implied.flow_gain_kg_per_s_v);
  s += "  friction:\n";
  s += Printf("    viscous_n_s_per_m: %.6g   # C_f = a2 m_E\n", r.implied.viscous_n_s_per_m);
  return s;
}

PistonReport IdentifyPiston(const LogSignals& log, const pneumatics::ActuatorParams& base,
                            const std::filesystem::path& profile_file, double mass_kg,
                            const PistonFitOptions& options) {
  PistonReport r;
  r.log_file = log.file;
  r.profile_file = profile_file;
  r.rows = log.t_s.size();
  r.period_s = log.period_s;
  r.duration_s = log.t_s.back() - log.t_s.front();
  r.fit = FitPistonModel(log, base, mass_kg, options);
  const pneumatics::ActuatorParams& p = r.fit.params;
  r.design_flow_gain_kg_per_s_v =
      p.valve.flow_model == pneumatics::ValveFlowModel::kLinear
          ? p.valve.flow_gain_kg_per_s_v
          : pneumatics::IsoFlowGain_kg_per_s_v(p.valve, p.thermo.initial_pressure_pa,
                                               p.thermo.supply_temperature_k);
  r.dead_zone_estimate_v = 0.5 *
                           (p.valve.dead_zone_fraction + p.valve.dead_zone_negative_fraction) *
                           p.valve.max_command_v;
  control::PlantModelParams design = sim::Eq5Params(p);
  design.flow_gain_kg_per_s_v = r.design_flow_gain_kg_per_s_v;
  r.design_model = control::Eq5(design, mass_kg);
  r.gains = control::GainsFromModel(r.design_model, control::DesignCoefficients(r.poles));
  return r;
}

nlohmann::ordered_json PistonReportJson(const PistonReport& r) {
  const PistonFit& f = r.fit;
  nlohmann::ordered_json j;
  j["log"] = r.log_file.string();
  j["rows"] = r.rows;
  j["period_s"] = r.period_s;
  j["duration_s"] = r.duration_s;
  j["method"] =
      "multiple-shooting output-error fit of the piston model (pneumatics::Advance, "
      "rigid piston of the equivalent mass) to y, p1, p2; Ceres Levenberg-Marquardt "
      "with bounds, numeric derivatives; the loop delay in physics steps by its profile (each "
      "delay tried fitted on a few segments)";
  j["profile"] = r.profile_file.string();
  j["equivalent_mass_kg"] = f.mass_kg;
  j["segment_s"] = static_cast<double>(f.segment_samples) * r.period_s;
  nlohmann::ordered_json est = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < std::min<std::size_t>(f.unknowns.size(), kPistonUnknowns); ++i) {
    const CalibrationUnknown& u = f.unknowns[i];
    est[u.name] = {
        {"value", f.values[i]},
        {"std_error", f.std_error[i]},
        {"ci95", {f.values[i] - 1.96 * f.std_error[i], f.values[i] + 1.96 * f.std_error[i]}},
        {"unit", u.unit},
        {"bounds", {u.lower, u.upper}},
        {"start", u.start},
        {"at_bound", f.at_bound[i]},
        {"identified", !f.at_bound[i]}};
    if (f.at_bound[i]) {
      est[u.name]["note"] =
          "at its bound: not identified by this log (the cost still falls past the bound, or "
          "does not change along it); std_error and ci95 are not meaningful";
    }
  }
  est["static_n"] = {
      {"value", f.static_n},
      {"std_error", f.static_std_error_n},
      {"ci95",
       {f.static_n - 1.96 * f.static_std_error_n, f.static_n + 1.96 * f.static_std_error_n}},
      {"unit", "N"}};
  est["loop_delay_s"] = {{"value", f.delay_s},
                         {"steps", f.delay_steps},
                         {"periods", f.delay_s / r.period_s},
                         {"unit", "s"}};
  j["estimates"] = est;
  j["nrmse_y_fit"] = f.nrmse_y_fit;
  j["nrmse_y_validation"] = f.nrmse_y_validation;
  j["nrmse_pressure_validation"] = f.nrmse_p_validation;
  j["residual_std"] = f.residual_std;
  j["fit_rows"] = f.fit_samples;
  j["converged"] = f.converged;
  j["iterations"] = f.iterations;
  j["delay_evaluations"] = f.delays_tried;
  j["controller_design"] = {
      {"flow_gain_kg_per_s_v", r.design_flow_gain_kg_per_s_v},
      {"viscous_n_s_per_m", f.params.friction.viscous_n_s_per_m},
      {"dead_zone_estimate_v", r.dead_zone_estimate_v},
      {"eq5", ModelJson(r.design_model)},
      {"pva_gains",
       {{"kp_v_per_m", r.gains.kp}, {"kv_v_s_per_m", r.gains.kv}, {"ka_v_s2_per_m", r.gains.ka}}}};
  return j;
}

std::string PistonReportText(const PistonReport& r) {
  const PistonFit& f = r.fit;
  std::string s;
  s += Printf(
      "log %s: %zu rows at %.4g ms, %.2f s; %zu rows fitted in segments of %.3g s, the "
      "rest held out\n",
      r.log_file.c_str(), r.rows, r.period_s * 1e3, r.duration_s, f.fit_samples,
      static_cast<double>(f.segment_samples) * r.period_s);
  s += Printf(
      "piston model (pneumatics of %s, m_E %.2f kg), fitted to y, p1, p2 (Ceres, "
      "bounded)\n",
      r.profile_file.c_str(), f.mass_kg);
  for (std::size_t i = 0; i < std::min<std::size_t>(f.unknowns.size(), kPistonUnknowns); ++i) {
    const CalibrationUnknown& u = f.unknowns[i];
    s += Printf(
        "  %-28s = %.5g +- %.2g %s%s\n", u.name.c_str(), f.values[i], 1.96 * f.std_error[i],
        u.unit.c_str(),
        f.at_bound[i] ? "  (at its bound: not identified, the interval is not meaningful)" : "");
  }
  s += Printf("  %-28s = %.5g +- %.2g N\n", "static_n", f.static_n, 1.96 * f.static_std_error_n);
  s += Printf("  %-28s = %.4g ms (%d physics steps, %.2f control periods)\n", "loop_delay",
              f.delay_s * 1e3, f.delay_steps, f.delay_s / r.period_s);
  s += Printf(
      "  (95 %% intervals from the covariance scaled by the residual variance; %s after "
      "%d iterations, %d delays profiled)\n",
      f.converged ? "converged" : "NOT converged", f.iterations, f.delays_tried);
  s += Printf("  NRMSE of y: fit %.4f, validation %.4f; of p1, p2: validation %.4f\n",
              f.nrmse_y_fit, f.nrmse_y_validation, f.nrmse_p_validation);
  if (f.nrmse_y_validation > kPoorFitNrmse) {
    s += Printf(
        "  warning: validation NRMSE of y above %.2f: the piston model explains this log "
        "poorly\n",
        kPoorFitNrmse);
  }
  s += Printf(
      "controller design on this valve: k_q = %.4g kg/(s V), C_f = %.4g N s/m, dead-zone "
      "estimate %.4g V\n",
      r.design_flow_gain_kg_per_s_v, f.params.friction.viscous_n_s_per_m, r.dead_zone_estimate_v);
  s += Printf(
      "  eq. 5 at m_E: b0 = %.5g m/(V s^3), a1 = %.5g 1/s^2, a2 = %.5g 1/s; kp = %.4g V/m, "
      "kv = %.4g V s/m, ka = %.4g V s^2/m\n",
      r.design_model.b0, r.design_model.a1, r.design_model.a2, r.gains.kp, r.gains.kv, r.gains.ka);
  return s;
}

std::string PistonProfileText(const PistonReport& r, const spec::RobotProfile& base) {
  const PistonFit& f = r.fit;
  if (base.controller_design.present) {
    throw InputError("robot profile: the base profile " + r.profile_file.string() +
                     " already has a 'controller_design' section; identify from a profile "
                     "without one");
  }
  spec::RobotProfile identified = base;
  identified.pneumatics = f.params;
  identified.controller_design.present = true;
  identified.controller_design.flow_gain_kg_per_s_v = r.design_flow_gain_kg_per_s_v;
  identified.controller_design.viscous_n_s_per_m = f.params.friction.viscous_n_s_per_m;
  identified.controller_design.dead_zone_estimate_v = r.dead_zone_estimate_v;
  std::map<std::string, std::string> notes =
      ChangedKeyNotes(base, identified, "identified by pneumarm identify");
  for (const char* key : {"flow_gain_kg_per_s_v", "viscous_n_s_per_m", "dead_zone_estimate_v"}) {
    notes[std::string("controller_design.") + key] = "from the identified valve and friction";
  }

  std::string head;
  head += "# Robot profile fragment written by `pneumarm identify`.\n";
  head += Printf("# A whole profile: %s with the piston model's parameters identified from\n",
                 r.profile_file.c_str());
  head += Printf("# log: %s (%zu rows at %.4g ms, %.2f s; m_E %.2f kg)\n", r.log_file.c_str(),
                 r.rows, r.period_s * 1e3, r.duration_s, f.mass_kg);
  head +=
      "# method: multiple-shooting output-error fit of the piston model to y, p1, p2 "
      "(Ceres,\n#   bounded Levenberg-Marquardt; the loop delay in physics steps by its profile)\n";
  head += "# estimates (95 % intervals from the covariance):\n";
  for (std::size_t i = 0; i < std::min<std::size_t>(f.unknowns.size(), kPistonUnknowns); ++i) {
    head += Printf("#   %s = %.5g +- %.2g %s%s\n", f.unknowns[i].name.c_str(), f.values[i],
                   1.96 * f.std_error[i], f.unknowns[i].unit.c_str(),
                   f.at_bound[i] ? " (at its bound: not identified)" : "");
  }
  head += Printf("#   static_n = %.5g +- %.2g N; loop delay %.4g ms (%d physics steps)\n",
                 f.static_n, 1.96 * f.static_std_error_n, f.delay_s * 1e3, f.delay_steps);
  head += Printf("# fit: NRMSE of y %.4f fitted, %.4f held out; of p1, p2 %.4f held out\n",
                 f.nrmse_y_fit, f.nrmse_y_validation, f.nrmse_p_validation);
  return spec::WriteRobotProfile(identified, CommentLines(head), notes);
}

void WritePistonFitFigure(const std::filesystem::path& png, const LogSignals& log,
                          const PistonReport& r) {
  const PistonFit& f = r.fit;
  const std::size_t split = f.fit_samples;
  const std::size_t n = log.t_s.size();
  const auto scaled = [](const std::vector<double>& v, std::size_t b, std::size_t e, double k) {
    std::vector<double> out;
    for (std::size_t i = b; i < e; ++i) out.push_back(v[i] * k);
    return out;
  };
  const auto part = [](const std::vector<double>& v, std::size_t b, std::size_t e) {
    return std::vector<double>(v.begin() + static_cast<long>(b), v.begin() + static_cast<long>(e));
  };
  experiment::SignalPanel position{"(a) piston position", "y [mm]", {}};
  position.curves.push_back({"y measured", log.t_s, scaled(log.y_m, 0, n, 1e3)});
  position.curves.push_back({Printf("model, fit segments (NRMSE %.3f)", f.nrmse_y_fit),
                             part(log.t_s, 0, split), scaled(f.predicted_y_m, 0, split, 1e3)});
  position.curves.push_back(
      {Printf("model, validation segments (NRMSE %.3f)", f.nrmse_y_validation),
       part(log.t_s, split, n), scaled(f.predicted_y_m, split, n, 1e3)});
  experiment::SignalPanel pressure{"(b) chamber pressures", "p [bar]", {}};
  pressure.curves.push_back({"p1 measured", log.t_s, scaled(log.p1_pa, 0, n, 1e-5)});
  pressure.curves.push_back({"p1 model", log.t_s, scaled(f.predicted_pa_pa, 0, n, 1e-5)});
  pressure.curves.push_back({"p2 measured", log.t_s, scaled(log.p2_pa, 0, n, 1e-5)});
  pressure.curves.push_back({"p2 model", log.t_s, scaled(f.predicted_pb_pa, 0, n, 1e-5)});
  experiment::SignalPanel error{"(c) measured - model", "y measured - model [mm]", {}};
  std::vector<double> residual(n);
  for (std::size_t k = 0; k < n; ++k) residual[k] = (log.y_m[k] - f.predicted_y_m[k]) * 1e3;
  error.curves.push_back({"residual", log.t_s, residual});
  experiment::SignalPanel command{"(d) valve command", "u [V]", {}};
  command.curves.push_back({"u", log.t_s, log.u_v});
  experiment::WriteSignalFigure(png, "identify, piston model: " + log.file.filename().string(),
                                {position, pressure, error, command});
}

void WriteFitFigure(const std::filesystem::path& png, const LogSignals& log,
                    const IdentifyReport& r) {
  const std::size_t split = r.linear.fit_samples;
  const auto mm = [](const std::vector<double>& v, std::size_t b, std::size_t e) {
    std::vector<double> out;
    for (std::size_t k = b; k < e; ++k) out.push_back(v[k] * 1e3);
    return out;
  };
  const auto part = [](const std::vector<double>& v, std::size_t b, std::size_t e) {
    return std::vector<double>(v.begin() + static_cast<long>(b), v.begin() + static_cast<long>(e));
  };
  const std::size_t n = log.t_s.size();
  experiment::SignalPanel position{"(a) piston position", "y [mm]", {}};
  position.curves.push_back({"y measured", log.t_s, mm(log.y_m, 0, n)});
  position.curves.push_back({Printf("model, fit part (NRMSE %.3f)", r.linear.nrmse_fit),
                             part(log.t_s, 0, split), mm(r.linear.predicted_y_m, 0, split)});
  position.curves.push_back({Printf("model, validation part (NRMSE %.3f)", r.linear.nrmse_validation),
                             part(log.t_s, split, n), mm(r.linear.predicted_y_m, split, n)});
  experiment::SignalPanel error{"(b) measured - model", "measured - model [mm]", {}};
  std::vector<double> residual(n);
  for (std::size_t k = 0; k < n; ++k) residual[k] = (log.y_m[k] - r.linear.predicted_y_m[k]) * 1e3;
  error.curves.push_back({"residual", log.t_s, residual});
  experiment::SignalPanel command{"(c) valve command", "u [V]", {}};
  command.curves.push_back({"u", log.t_s, log.u_v});
  experiment::WriteSignalFigure(png, "identify: " + log.file.filename().string(),
                                {position, error, command});
}

}  // namespace pneumarm::identify
