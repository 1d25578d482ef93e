#include "pneumarm/identify/identify_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <string>

#include "pneumarm/input_error.hpp"

#include "pneumarm/identify/calibration.hpp"
#include "pneumarm/identify/fit_uncertainty.hpp"
#include "pneumarm/plot/gnuplot.hpp"
#include "pneumarm/sim/linearization.hpp"

namespace pneumarm::identify {
namespace {

// entry i of a fit's per-unknown vector (0, false where a fit built by hand left it short)
template <class T>
T EntryOf(const std::vector<T>& v, std::size_t i) {
  return i < v.size() ? static_cast<T>(v[i]) : T{};
}

std::string Printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Printf(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

// the interval's parts of the fit's parameter i (the unknowns, then the loop delay at
// their count); a fit built by hand without them: the cluster-robust error alone
IntervalParts PartsOf(const PistonFit& f, std::size_t i) {
  if (i < f.interval.size()) return f.interval[i];
  IntervalParts p;
  p.sandwich = i < f.unknowns.size() ? EntryOf(f.std_error, i) : f.delay_std_error_s;
  p.robust = p.total = p.sandwich;
  return p;
}

// the interval's parts in the JSON (standard errors in the estimate's unit)
nlohmann::ordered_json PartsJson(const IntervalParts& p) {
  nlohmann::ordered_json by_split = nlohmann::ordered_json::object();
  for (const IntervalParts::Split& sp : p.splits) {
    by_split[sp.name] = {{"std_error_mismatch", sp.mismatch},
                         {"contrast", sp.contrast},
                         {"contrast_noise", sp.contrast_noise}};
  }
  nlohmann::ordered_json held = nlohmann::ordered_json::object();
  for (const IntervalParts::Held& h : p.held_by_constant) held[h.key] = h.std_error;
  return {{"std_error_total", p.total},
          {"std_error_robust", p.robust},
          {"std_error_sandwich", p.sandwich},
          {"std_error_jackknife", p.jackknife},
          {"std_error_mismatch", p.mismatch},
          {"std_error_minima", p.minima},
          {"std_error_held", p.held},
          {"held_by_constant", held},
          {"mismatch_by_split", by_split},
          {"mismatch_dominates", p.mismatch_dominates}};
}

// the interval's parts in the text: the robust and the mismatch half-widths, and a flag
// where the mismatch part dominates (empty for a fit without a mismatch part)
std::string PartsText(const IntervalParts& p, double t) {
  if (p.mismatch <= 0.0 && p.minima <= 0.0 && p.held <= 0.0) return "";
  const std::string minima = p.minima > 0.0 ? Printf(", minima +- %.2g", t * p.minima) : "";
  const std::string held = p.held > 0.0 ? Printf(", held +- %.2g", t * p.held) : "";
  return Printf("  [robust +- %.2g, mismatch +- %.2g%s%s%s]", t * p.robust, t * p.mismatch,
                minima.c_str(), held.c_str(), p.mismatch_dominates ? ": MISMATCH DOMINATES" : "");
}

nlohmann::ordered_json ModelJson(const control::LinearModel& m) {
  return {{"b0_m_per_v_s3", m.b0}, {"a1_per_s2", m.a1}, {"a2_per_s", m.a2}};
}

nlohmann::ordered_json TimeJson(const LogTiming& t) {
  nlohmann::ordered_json gaps = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < t.gap_start_s.size(); ++i) {
    gaps.push_back({{"after_s", t.gap_start_s[i]}, {"length_s", t.gap_length_s[i]}});
  }
  return {{"period_s", t.period_s},
          {"tolerance", t.tolerance},
          {"jittered_steps", t.jittered_steps},
          {"max_timing_error", t.max_timing_error},
          {"pieces", t.pieces},
          {"gaps", gaps}};
}

std::string TimeText(const LogTiming& t) {
  std::string s;
  if (t.jittered_steps > 0) {
    s += Printf("  time: %zu steps off the period, by up to %.3g %% of it (tolerance %.3g %%)\n",
                t.jittered_steps, 100.0 * t.max_timing_error, 100.0 * t.tolerance);
  }
  if (t.pieces > 1) {
    s += Printf("  time: %zu gaps split the log into %zu pieces:", t.pieces - 1, t.pieces);
    for (std::size_t i = 0; i < t.gap_start_s.size() && i < 8; ++i) {
      s += Printf(" %.4g ms after %.4g s%s", t.gap_length_s[i] * 1e3, t.gap_start_s[i],
                  i + 1 < t.gap_start_s.size() ? "," : "");
    }
    s += t.gap_start_s.size() > 8 ? " ...\n" : "\n";
  }
  return s;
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
  r.timing = TimingOf(log);
  r.linear = FitLinearModel(UniformLog(log, &r.resampled), options);
  r.eq5_params = eq5_params;
  r.implied = ImpliedByEq5(eq5_params, r.linear.model);
  r.gains = control::GainsFromModel(r.linear.model, control::DesignCoefficients(r.poles));
  return r;
}

double DeadZoneShare(const LogSignals& log, const pneumatics::ValveParams& valve,
                     std::size_t rows) {
  const std::size_t n = std::min(rows, log.u_v.size());
  if (n == 0) return 0.0;
  std::size_t inside = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double u = log.u_v[k] - valve.null_offset_v;
    const double overlap_v =
        (u >= 0.0 ? valve.dead_zone_fraction : valve.dead_zone_negative_fraction) *
        valve.max_command_v;
    inside += std::abs(u) < overlap_v;
  }
  return static_cast<double>(inside) / static_cast<double>(n);
}

bool LinearDescribesLog(const IdentifyReport& r) {
  const bool dead_zone_ok = std::isnan(r.dead_zone_share) || r.dead_zone_share <= kMaxDeadZoneShare;
  return r.linear.nrmse_validation <= kPoorFitNrmse && dead_zone_ok;
}

ModelChoice ChooseModel(const IdentifyReport& linear, const PistonReport& piston) {
  const double l = linear.linear.nrmse_validation, p = piston.fit.nrmse_y_validation;
  if (!LinearDescribesLog(linear)) {
    return {"piston", Printf("the linear model does not describe the log (validation NRMSE of y "
                             "%.3g, limit %.2g; command inside the dead zone in %.0f %% of the "
                             "rows, limit %.0f %%)",
                             l, kPoorFitNrmse, 100.0 * linear.dead_zone_share,
                             100.0 * kMaxDeadZoneShare)};
  }
  if (p < 0.5 * l) {
    return {"piston", Printf("the piston model predicts the held-out y better (NRMSE %.3g "
                             "against the linear model's %.3g)",
                             p, l)};
  }
  return {"linear", Printf("the linear model describes the log (validation NRMSE of y %.3g; the "
                           "piston model's %.3g is not better by a factor of 2)",
                           l, p)};
}

nlohmann::ordered_json ReportJson(const IdentifyReport& r) {
  nlohmann::ordered_json j;
  j["log"] = r.log_file.string();
  j["rows"] = r.rows;
  j["period_s"] = r.period_s;
  j["duration_s"] = r.duration_s;
  j["method"] = "output-error fit of b0 / (s^3 + a2 s^2 + a1 s), zero-order-hold input, Ceres "
                "Levenberg-Marquardt from a state-variable-filter least-squares start";
  j["time"] = TimeJson(r.timing);
  j["time_base"] = r.resampled ? "the log's longest piece resampled at the period (jittered "
                                 "time stamps or gaps)"
                               : "the log's own, uniform";
  j["linear_model"] = ModelJson(r.linear.model);
  j["linear_model_std_error"] = ModelJson(r.linear.std_error);
  j["start_estimate"] = ModelJson(r.linear.initial);
  j["input_offset_v"] = r.linear.input_offset_v;
  j["input_delay_periods"] = r.linear.input_delay_periods;
  j["input_delay_s"] = r.linear.input_delay_periods * r.period_s;
  j["fit_rows"] = r.linear.fit_samples;
  j["nrmse_fit"] = r.linear.nrmse_fit;
  j["nrmse_validation"] = r.linear.nrmse_validation;
  j["validation_nrmse_limit"] = kPoorFitNrmse;
  if (std::isnan(r.dead_zone_share)) {
    j["dead_zone_share"] = nullptr;
  } else {
    j["dead_zone_share"] = r.dead_zone_share;
  }
  j["dead_zone_share_limit"] = kMaxDeadZoneShare;
  j["describes_log"] = LinearDescribesLog(r);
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
  s += TimeText(r.timing);
  if (r.resampled) {
    s += "  (the log's time stamps are jittered or have gaps: the linear model is fitted on its "
         "longest piece resampled at the period)\n";
  }
  s += "model y/u = b0 / (s^3 + a2 s^2 + a1 s), output-error fit (Ceres)\n";
  s += Printf("  b0 = %.5g +- %.2g m/(V s^3)\n", f.model.b0, 1.96 * f.std_error.b0);
  s += Printf("  a1 = %.5g +- %.2g 1/s^2\n", f.model.a1, 1.96 * f.std_error.a1);
  s += Printf("  a2 = %.5g +- %.2g 1/s\n", f.model.a2, 1.96 * f.std_error.a2);
  s += Printf("  (95 %% intervals from the covariance; input offset %.4g V; input delay %d "
              "periods, %.4g ms; %s after %d iterations)\n",
              f.input_offset_v, f.input_delay_periods, f.input_delay_periods * r.period_s * 1e3,
              f.converged ? "converged" : "NOT converged", f.iterations);
  s += Printf("  NRMSE of y: fit %.4f, validation %.4f\n", f.nrmse_fit, f.nrmse_validation);
  if (!std::isnan(r.dead_zone_share)) {
    s += Printf("  the command lies inside the valve's dead zone in %.1f %% of the fitted rows%s\n",
                100.0 * r.dead_zone_share,
                r.dead_zone_share > kMaxDeadZoneShare
                    ? ": the linear model (no dead zone) does not describe this log"
                    : "");
  }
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
  r.timing = TimingOf(log);
  // the force balance's profile once: the report's, and what the fit's default source reads
  r.friction_shape_profile =
      ProfileFrictionShape(log, mass_kg, base.cylinder.area_m2, FrictionShapeOptionsOf(base));
  r.fit = FitPistonModel(log, base, mass_kg, options, &r.friction_shape_profile);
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

namespace {

nlohmann::ordered_json FrictionShapeJson(const FrictionShapeProfile& p) {
  nlohmann::ordered_json j = {
      {"method",
       "the force balance A (p1 - p2) - m_E y'' on the sliding rows (y', y'' from local "
       "quadratics), the steady sliding friction fitted by least squares (each force and C_f "
       "non-negative) for each Stribeck exponent with its best Stribeck velocity "
       "(identify/friction_shape)"},
      {"computed", p.computed}};
  if (!p.computed) {
    j["reason"] = p.reason;
    return j;
  }
  const auto entry = [](const FrictionShapeEntry& e) {
    nlohmann::ordered_json s = {{"exponent", e.exponent}, {"feasible", e.feasible}};
    if (e.feasible) {
      s["stribeck_velocity_m_per_s"] = e.stribeck_velocity_m_per_s;
      s["coulomb_n"] = e.coulomb_n;
      s["static_excess_n"] = e.static_excess_n;
      s["viscous_n_s_per_m"] = e.viscous_n_s_per_m;
      s["cost_increase"] = e.cost_increase;
      s["admissible"] = e.admissible;
    }
    return s;
  };
  nlohmann::ordered_json shapes = nlohmann::ordered_json::array();
  for (const FrictionShapeEntry& e : p.shapes) shapes.push_back(entry(e));
  j["rows"] = p.rows;
  j["speed_p50_m_per_s"] = p.speed_p50_m_per_s;
  j["speed_p99_m_per_s"] = p.speed_p99_m_per_s;
  j["residual_n"] = p.residual_n;
  j["correlation_rows"] = p.correlation_rows;
  j["threshold"] = p.threshold;
  j["best_exponent"] = p.shapes[p.best].exponent;
  j["shapes"] = shapes;
  j["viscous_n_s_per_m_over_admissible"] = {p.viscous_low_n_s_per_m, p.viscous_high_n_s_per_m};
  j["coulomb_n_over_admissible"] = {p.coulomb_low_n, p.coulomb_high_n};
  j["viscous_pinned"] = p.viscous_pinned;
  j["profile_shape"] = entry(p.own_shape);
  j["best_std_error"] = {{"of", "the best shape's, that shape held"},
                         {"coulomb_n", p.coulomb_std_error_n},
                         {"static_excess_n", p.static_excess_std_error_n},
                         {"viscous_n_s_per_m", p.viscous_std_error_n_s_per_m}};
  j["advice"] = FrictionShapeAdvice(p);
  return j;
}

std::string FrictionShapeText(const FrictionShapeProfile& p) {
  if (!p.computed) return "  friction's shape against the log: not profiled (" + p.reason + ")\n";
  const FrictionShapeEntry& best = p.shapes[p.best];
  std::string s = Printf(
      "  friction's shape against the log (the force balance on %zu sliding rows, speeds to "
      "%.0f mm/s): best Stribeck exponent %.3g at %.3g mm/s; over the shapes the log cannot "
      "tell apart C_f %.4g..%.4g N s/m, F_c %.4g..%.4g N: C_f %s\n",
      p.rows, 1e3 * p.speed_p99_m_per_s, best.exponent, 1e3 * best.stribeck_velocity_m_per_s,
      p.viscous_low_n_s_per_m, p.viscous_high_n_s_per_m, p.coulomb_low_n, p.coulomb_high_n,
      p.viscous_pinned ? "pinned" : "not pinned");
  if (p.own_shape.feasible) {
    s += Printf("  the profile's Stribeck curve (exponent %.3g at %.3g mm/s) against the force "
                "balance: %s (its cost above the best's %.3g, the threshold %.3g)\n",
                p.own_shape.exponent, 1e3 * p.own_shape.stribeck_velocity_m_per_s,
                p.own_shape.admissible ? "admissible" : "rejected", p.own_shape.cost_increase,
                p.threshold);
  }
  const std::string advice = FrictionShapeAdvice(p);
  if (!advice.empty()) s += "  warning: " + advice + "\n";
  return s;
}

}  // namespace

nlohmann::ordered_json PistonReportJson(const PistonReport& r) {
  const PistonFit& f = r.fit;
  nlohmann::ordered_json j;
  j["log"] = r.log_file.string();
  j["rows"] = r.rows;
  j["period_s"] = r.period_s;
  j["duration_s"] = r.duration_s;
  j["method"] =
      "multiple-shooting output-error fit of the piston model (pneumatics::Advance, "
      "rigid piston of the equivalent mass) on the log's own time stamps to y, p1, p2; Ceres "
      "Levenberg-Marquardt with bounds, numeric derivatives; the loop delay continuous, "
      "profiled (each delay tried fitted on a few segments) then fitted with the rest; 95 % "
      "intervals cluster-robust over the segments (sandwich estimator, Student t)";
  j["profile"] = r.profile_file.string();
  j["equivalent_mass_kg"] = f.mass_kg;
  j["segment_s"] = static_cast<double>(f.segment_samples) * r.period_s;
  j["time"] = TimeJson(r.timing);
  nlohmann::ordered_json est = nlohmann::ordered_json::object();
  const double tq = f.t_quantile;
  for (std::size_t i = 0; i < f.unknowns.size(); ++i) {
    const CalibrationUnknown& u = f.unknowns[i];
    const IntervalParts parts = PartsOf(f, i);
    est[u.name] = {
        {"value", EntryOf(f.values, i)},
        {"std_error", EntryOf(f.std_error, i)},
        {"std_error_white", EntryOf(f.std_error_white, i)},
        {"ci95",
         {EntryOf(f.values, i) - tq * parts.total, EntryOf(f.values, i) + tq * parts.total}},
        {"ci95_robust",
         {EntryOf(f.values, i) - tq * parts.robust, EntryOf(f.values, i) + tq * parts.robust}},
        {"interval", PartsJson(parts)},
        {"unit", u.unit},
        {"bounds", {u.lower, u.upper}},
        {"start", u.start},
        {"at_bound", EntryOf(f.at_bound, i)},
        {"identified", !EntryOf(f.at_bound, i)}};
    if (EntryOf(f.at_bound, i)) {
      est[u.name]["note"] =
          "at its bound: not identified by this log (the cost still falls past the bound, or "
          "does not change along it); std_error and ci95 are not meaningful";
    }
  }
  IntervalParts static_parts = f.static_interval;
  if (f.interval.empty()) static_parts.sandwich = static_parts.robust = static_parts.total = f.static_std_error_n;
  const IntervalParts delay_parts = PartsOf(f, f.unknowns.size());
  est["static_n"] = {
      {"value", f.static_n},
      {"std_error", f.static_std_error_n},
      {"ci95", {f.static_n - tq * static_parts.total, f.static_n + tq * static_parts.total}},
      {"ci95_robust", {f.static_n - tq * static_parts.robust, f.static_n + tq * static_parts.robust}},
      {"interval", PartsJson(static_parts)},
      {"unit", "N"}};
  est["loop_delay_s"] = {
      {"value", f.delay_s},
      {"std_error", f.delay_std_error_s},
      {"std_error_white", f.delay_std_error_white_s},
      {"ci95", {f.delay_s - tq * delay_parts.total, f.delay_s + tq * delay_parts.total}},
      {"ci95_robust", {f.delay_s - tq * delay_parts.robust, f.delay_s + tq * delay_parts.robust}},
      {"interval", PartsJson(delay_parts)},
      {"periods", f.delay_s / r.period_s},
      {"at_bound", f.delay_at_bound},
      {"side", "valve command (a transport delay of u)"},
      {"unit", "s"}};
  j["estimates"] = est;
  j["t_quantile"] = tq;
  if (f.correlation.size() == f.unknowns.size() + 1) {
    nlohmann::ordered_json names = nlohmann::ordered_json::array();
    for (const CalibrationUnknown& u : f.unknowns) names.push_back(u.name);
    names.push_back("loop_delay_s");
    j["correlation"] = {{"parameters", names},
                        {"of", "the cluster-robust (sandwich) covariance; 0 off the diagonal "
                               "of an estimate on its bound"},
                        {"matrix", f.correlation}};
  }
  j["intervals"] =
      "ci95 = value +- t_quantile x std_error_total, std_error_total = sqrt(robust^2 + "
      "mismatch^2 + minima^2 + held^2): "
      "robust the larger of the cluster-robust sandwich and the delete-one-segment jackknife; "
      "mismatch the largest over five splits of the data (position against pressure residuals, "
      "rows slower against faster than the median speed, commands smaller against larger than "
      "the median, extending against retracting, first against second half) of the distance "
      "between the full estimate and each part's one-step estimate beyond 1.96 x its noise; "
      "ci95_robust the robust part alone. No split sees a bias every part shares equally. "
      "Where the first fit and its restarts ended in minima whose costs lie within the noise of "
      "the least's (below noise_floor.minima.tolerance), std_error_total holds in quadrature "
      "their spread about the kept estimate, std_error_minima (zero where one minimum is within). "
      "std_error_held is the held-constants (consider) part: the estimate's standard deviation "
      "from the model constants the fit holds at the profile's values (held_constants: each "
      "one's stated range and its source), to first order, the constants in quadrature "
      "(held_by_constant: each one's)";
  nlohmann::ordered_json held = nlohmann::ordered_json::array();
  for (const PistonFit::HeldSpread& h : f.held_constants) {
    held.push_back({{"key", "pneumatics." + h.key},
                    {"value", h.value},
                    {"range", {h.lower, h.upper}},
                    {"std_dev", h.std_dev},
                    {"log_value", h.log_value},
                    {"log_std_dev", std::isfinite(h.log_std_dev) ? nlohmann::ordered_json(h.log_std_dev)
                                                                 : nlohmann::ordered_json()},
                    {"combined_value", h.combined_value},
                    {"combined_std_dev", h.combined_std_dev},
                    {"unit", h.unit},
                    {"source", h.source}});
  }
  j["held_constants"] = held;
  nlohmann::ordered_json optional = nlohmann::ordered_json::array();
  for (const OptionalUnknown& o : f.optional) {
    optional.push_back({{"name", o.name},
                        {"switched_on", o.switched_on},
                        {"reason", o.reason},
                        {"default", o.default_value},
                        {"value_when_free", o.value},
                        {"std_error_when_free", o.std_error},
                        {"ci95_when_free", {o.ci95_low, o.ci95_high}},
                        {"at_bound", o.at_bound},
                        {"unit", o.unit}});
  }
  j["optional_unknowns"] = {
      {"criterion",
       "switched on where the cluster-robust 95 % interval, all candidates free, excludes the "
       "profile's value (a Wald test at 5 % on the sandwich covariance)"},
      {"delta_bic_white", f.optional_delta_bic_white},
      {"candidates", optional}};
  if (f.structure.asked) {
    nlohmann::ordered_json trials = nlohmann::ordered_json::array();
    for (const StructureTrial& t : f.structure.trials) {
      nlohmann::ordered_json freed = nlohmann::ordered_json::object();
      for (const StructureEstimate& e : t.estimates) {
        freed[e.name] = {{"value", e.value},
                         {"ci95", {e.ci95_low, e.ci95_high}},
                         {"at_bound", e.at_bound},
                         {"unit", e.unit}};
      }
      trials.push_back({{"structure", t.name},
                        {"gas", t.structure.gas == pneumatics::ThermoModel::kEnergy ? "energy"
                                                                                    : "polytropic"},
                        {"spool_order", t.structure.spool_order},
                        {"fitted", t.skipped.empty()},
                        {"parameters", t.parameters},
                        {"cost", t.skipped.empty() ? nlohmann::ordered_json(t.cost) : nullptr},
                        {"cost_ratio", t.skipped.empty() ? nlohmann::ordered_json(t.cost_ratio) : nullptr},
                        {"delta_bic", t.skipped.empty() && std::isfinite(t.delta_bic)
                                          ? nlohmann::ordered_json(t.delta_bic)
                                          : nullptr},
                        {"loop_delay_s", t.skipped.empty() ? nlohmann::ordered_json(t.delay_s) : nullptr},
                        {"freed", freed},
                        {"on_bound", t.on_bound},
                        {"on_physical_limit", t.on_limit},
                        {"kept", t.kept},
                        {"reason", t.reason}});
    }
    j["structure"] = {{"criterion", StructureRule()},
                      {"profile", f.structure.profile},
                      {"profile_cost", f.structure.profile_cost},
                      {"profile_cost_before_continued", f.structure.profile_cost_before},
                      {"profile_cost_ratio", f.structure.profile_cost_ratio},
                      {"segments", f.structure.segments},
                      {"tried_any", f.structure.tried},
                      {"tried", trials},
                      {"kept", f.structure.kept},
                      {"reason", f.structure.reason}};
  }
  nlohmann::ordered_json curve = nlohmann::ordered_json::array();
  for (const auto& [d, c] : f.delay_profile) curve.push_back({{"delay_s", d}, {"cost", c}});
  j["delay_cost_curve"] = curve;
  nlohmann::ordered_json starts = nlohmann::ordered_json::array();
  for (const SegmentStart& st : f.starts) {
    starts.push_back({{"row", st.begin},
                      {"t_s", st.t_s},
                      {"velocity_m_per_s", st.velocity_m_per_s},
                      {"p1_shift_pa", st.pa_shift_pa},
                      {"p2_shift_pa", st.pb_shift_pa},
                      {"mismatch", st.mismatch}});
  }
  j["segment_starts"] = {
      {"pressure_noise_pa", f.pressure_noise_pa},
      {"flag_above_pa", kStartShiftNoiseMultiple * f.pressure_noise_pa},
      {"flagged", f.mismatched_starts},
      {"segments", f.starts.size()},
      {"model_mismatch", f.start_mismatch},
      {"starts", starts}};
  j["nrmse_y_fit"] = f.nrmse_y_fit;
  j["nrmse_y_validation"] = f.nrmse_y_validation;
  j["nrmse_pressure_validation"] = f.nrmse_p_validation;
  j["residual_std"] = f.residual_std;
  j["noise_floor"] = {{"cost", f.noise_floor_cost},
                      {"cost_ratio", f.cost_ratio},
                      {"cost_ratio_first_fit", f.cost_ratio_first},
                      {"restarts", f.restarts},
                      {"restart_kept", f.restart_kept},
                      {"model_mismatch", f.cost_mismatch}};
  {
    // the minima the first fit and its restarts ended in, their costs over the floor
    nlohmann::ordered_json costs = nlohmann::ordered_json::array();
    for (const PistonFit::Minimum& m : f.minima) {
      costs.push_back(f.noise_floor_cost > 0.0 ? m.cost / f.noise_floor_cost : 0.0);
    }
    j["noise_floor"]["minima"] = {
        {"cost_ratios", costs},
        {"tolerance", f.minima_tolerance},
        {"within_noise", f.minima_within},
        {"nearest_outside_over_tolerance", std::isfinite(f.minima_nearest_outside)
                                               ? nlohmann::ordered_json(f.minima_nearest_outside)
                                               : nlohmann::ordered_json(nullptr)}};
  }
  if (f.friction_from == "chain" || f.friction_from == kFrictionChainNotPinned ||
      f.friction_from == kFrictionChainViscous) {
    j["friction_from"] = {{"source", f.friction_from},
                          {"method", "fitted with the valve and the delay by the whole chain"}};
  } else if (f.friction_from == kFrictionForceBalance) {
    const pneumatics::FrictionParams& held = f.params.friction;
    j["friction_from"] = {
        {"source", f.friction_from},
        {"method",
         "the force balance on the measured pressures (friction_shape_profile), which pins C_f: "
         "F_c and C_f held in the chain's fit of the valve, the breakaway's excess F_s - F_c "
         "and the delay, with the profile's Stribeck curve where the force balance finds it "
         "admissible (friction_shape_profile.profile_shape), else the best shape's where the "
         "sliding rows see its excess, else the profile's; F_c's and C_f's intervals hold "
         "their spread over the admissible shapes (mismatch_by_split.stribeck_shapes)"},
        {"stribeck_curve", f.friction_curve},
        {"stribeck_velocity_m_per_s", held.stribeck_velocity_m_per_s},
        {"stribeck_exponent", held.stribeck_exponent}};
  } else {
    j["friction_from"] = {
        {"source", f.friction_from},
        {"method",
         "a mechanical output-error fit of y driven by the measured chamber pressures "
         "(identify/friction_fit), per segment from the measured position with a fitted start "
         "velocity; " +
             std::string(f.friction_from != "pressures-start"
                             ? "held at its estimates and intervals in the chain's fit"
                             : "the chain's fit of all six started from it")},
        {"cost_ratio", f.friction_cost_ratio},
        {"nrmse_y_fit", f.friction_nrmse_y},
        {"segments", f.friction_segments}};
  }
  j["friction_shape_profile"] = FrictionShapeJson(r.friction_shape_profile);
  j["fit_rows"] = f.fit_samples;
  j["converged"] = f.converged;
  // the Gauss-Newton step from the fit's end in standard errors, and those taken
  j["final_step_standard_errors"] = f.final_step_length;
  j["gauss_newton_steps"] = f.continuations;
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
  s += TimeText(r.timing);
  s += Printf(
      "piston model (pneumatics of %s, m_E %.2f kg), fitted to y, p1, p2 (Ceres, "
      "bounded)\n",
      r.profile_file.c_str(), f.mass_kg);
  for (std::size_t i = 0; i < f.unknowns.size(); ++i) {
    const CalibrationUnknown& u = f.unknowns[i];
    const IntervalParts parts = PartsOf(f, i);
    s += Printf(
        "  %-28s = %.5g +- %.2g %s%s%s\n", u.name.c_str(), EntryOf(f.values, i),
        f.t_quantile * parts.total, u.unit.c_str(),
        EntryOf(f.at_bound, i) ? "  (at its bound: not identified, the interval is not meaningful)" : "",
        PartsText(parts, f.t_quantile).c_str());
  }
  for (const OptionalUnknown& o : f.optional) {
    s += Printf("  optional %-19s %s: free %.5g in [%.5g, %.5g] %s, %s\n", o.name.c_str(),
                o.switched_on ? "ON " : "off", o.value, o.ci95_low, o.ci95_high, o.unit.c_str(),
                o.reason.c_str());
  }
  if (f.structure.asked) {
    s += Printf("  structure: the profile's %s, cost %.4g (%.3g x the noise floor; %.4g before "
                "it was continued), %zu segments\n",
                f.structure.profile.c_str(), f.structure.profile_cost,
                f.structure.profile_cost_ratio, f.structure.profile_cost_before,
                f.structure.segments);
    for (const StructureTrial& t : f.structure.trials) {
      std::string freed;
      for (const StructureEstimate& e : t.estimates) {
        freed += Printf(", %s %.4g in [%.4g, %.4g] %s%s", e.name.c_str(), e.value, e.ci95_low,
                        e.ci95_high, e.unit.c_str(), e.at_bound ? " (at its bound)" : "");
      }
      if (t.skipped.empty()) {
        s += Printf("  structure %s %s: cost %.4g (%.3g x), k %d, delta_bic %.3g, delay %.4g ms%s; %s\n",
                    t.kept ? "KEPT" : "    ", t.name.c_str(), t.cost, t.cost_ratio, t.parameters,
                    t.delta_bic, t.delay_s * 1e3, freed.c_str(), t.reason.c_str());
      } else {
        s += Printf("  structure      %s: %s\n", t.name.c_str(), t.reason.c_str());
      }
    }
    s += Printf("  structure kept: %s (%s)\n", f.structure.kept.c_str(), f.structure.reason.c_str());
  }
  {
    IntervalParts static_parts = f.static_interval;
    if (f.interval.empty()) static_parts.robust = static_parts.total = f.static_std_error_n;
    s += Printf("  %-28s = %.5g +- %.2g N%s\n", "static_n", f.static_n,
                f.t_quantile * static_parts.total, PartsText(static_parts, f.t_quantile).c_str());
    IntervalParts delay_parts = PartsOf(f, f.unknowns.size());
    for (double* x : {&delay_parts.robust, &delay_parts.mismatch, &delay_parts.minima,
                      &delay_parts.held}) {
      *x *= 1e3;  // [ms]
    }
    s += Printf("  %-28s = %.4g +- %.2g ms (%.2f control periods, on the valve command)%s\n",
                "loop_delay", f.delay_s * 1e3, f.t_quantile * delay_parts.total * 1e3,
                f.delay_s / r.period_s, PartsText(delay_parts, f.t_quantile).c_str());
  }
  s += Printf(
      "  (95 %% intervals over %zu segments, t quantile %.3g: robust (the larger of the "
      "cluster-robust sandwich and the delete-one-segment jackknife) and model mismatch (what "
      "position and pressures, slow and fast rows, small and large commands, extending and "
      "retracting, the two halves disagree by beyond their noise), the minima within the noise and the held constants in quadrature; %s after %d iterations, %d delays profiled)\n",
      f.starts.size(), f.t_quantile, f.converged ? "converged" : "NOT converged", f.iterations,
      f.delays_tried);
  s += Printf("  the Gauss-Newton step from the fit's end: %.2g standard errors long (converged "
              "at most %.2g); steps taken from where the solver stopped: %d\n",
              f.final_step_length, kConvergedStepLength, f.continuations);
  double largest = 0.0;
  for (const SegmentStart& st : f.starts) {
    largest = std::max({largest, std::abs(st.pa_shift_pa), std::abs(st.pb_shift_pa)});
  }
  s += Printf(
      "  segment starts: pressures shifted by up to %.3g kPa from the measured (sensor noise "
      "%.3g kPa); %zu of %zu above %.0f x the noise%s\n",
      largest * 1e-3, f.pressure_noise_pa * 1e-3, f.mismatched_starts, f.starts.size(),
      kStartShiftNoiseMultiple,
      f.start_mismatch ? ": MODEL MISMATCH, the starts absorb what the model does not describe"
                       : "");
  s += Printf("  cost %.3g x the sensors' noise floor (first fit %.3g; %d restarts, kept %d)%s\n",
              f.cost_ratio, f.cost_ratio_first, f.restarts, f.restart_kept,
              f.cost_mismatch ? ": MODEL MISMATCH, the residuals are not the sensors' noise and "
                                "the intervals do not hold"
                              : "");
  if (f.minima.size() > 1) {
    s += Printf("  minima of the first fit and its restarts: %d of %zu within the noise of the least "
                "(cost difference below %.3g), their spread a part of each interval\n",
                f.minima_within, f.minima.size(), f.minima_tolerance);
  }
  if (!f.held_constants.empty()) {
    s += "  held constants (each interval's held part, to first order; their range's std dev, "
         "combined with what the log says of them):";
    for (std::size_t k = 0; k < f.held_constants.size(); ++k) {
      const PistonFit::HeldSpread& h = f.held_constants[k];
      s += Printf("%s %s %.4g in [%.4g, %.4g] sd %.2g %s (with the log: %.4g +- %.2g)",
                  k == 0 ? "" : ";", h.key.c_str(), h.value, h.lower, h.upper, h.std_dev,
                  h.unit.c_str(), h.combined_value, h.combined_std_dev);
    }
    s += "\n";
  }
  if (f.friction_from == kFrictionChainNotPinned) {
    s += "  friction from the chain: the force balance does not pin C_f (below)\n";
  } else if (f.friction_from == kFrictionChainViscous) {
    s += "  friction from the chain: the profile's friction is viscous alone\n";
  } else if (f.friction_from == kFrictionForceBalance) {
    s += Printf("  friction from the force balance on the measured pressures (below): F_c and C_f "
                "held in the chain's fit, the Stribeck curve %s (v_s %.3g mm/s, exponent %.3g)\n",
                f.friction_curve.c_str(), 1e3 * f.params.friction.stribeck_velocity_m_per_s,
                f.params.friction.stribeck_exponent);
  } else if (f.friction_from != "chain") {
    s += Printf("  friction from the measured pressures (%s): the mechanical fit's cost %.3g x the "
                "position's noise floor, NRMSE of y %.4f over %zu segments%s\n",
                f.friction_from.c_str(), f.friction_cost_ratio, f.friction_nrmse_y,
                f.friction_segments,
                f.friction_from != "pressures-start" ? "; held in the chain's fit"
                                               : "; the chain's fit started from it");
  }
  s += FrictionShapeText(r.friction_shape_profile);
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
  // the fit's delay is the command side's and the sensor side's sum (a log shows only
  // that, docs/identify.md "The loop delay"): all of it on the command side
  identified.pneumatics.sensor_delay_s = 0.0;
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
      "(Ceres,\n#   bounded Levenberg-Marquardt; the loop delay at its value, searched apart)\n";
  head +=
      "# estimates (95 % intervals over the segments: robust and model mismatch in "
      "quadrature):\n";
  for (std::size_t i = 0; i < f.unknowns.size(); ++i) {
    head += Printf("#   %s = %.5g +- %.2g %s%s\n", f.unknowns[i].name.c_str(), EntryOf(f.values, i),
                   f.t_quantile * PartsOf(f, i).total, f.unknowns[i].unit.c_str(),
                   EntryOf(f.at_bound, i) ? " (at its bound: not identified)" : "");
  }
  head += Printf("#   static_n = %.5g +- %.2g N; loop delay %.4g ms (%d physics steps)\n",
                 f.static_n,
                 f.t_quantile * (f.interval.empty() ? f.static_std_error_n : f.static_interval.total),
                 f.delay_s * 1e3, f.delay_steps);
  if (f.structure.asked) {
    head += Printf("# structure: %s (chosen from the log among %zu others: %s)\n",
                   f.structure.kept.c_str(), f.structure.trials.size(), f.structure.reason.c_str());
  }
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
  plot::SignalPanel position{"(a) piston position", "y [mm]", {}};
  position.curves.push_back({"y measured", log.t_s, scaled(log.y_m, 0, n, 1e3)});
  position.curves.push_back({Printf("model, fit segments (NRMSE %.3f)", f.nrmse_y_fit),
                             part(log.t_s, 0, split), scaled(f.predicted_y_m, 0, split, 1e3)});
  position.curves.push_back(
      {Printf("model, validation segments (NRMSE %.3f)", f.nrmse_y_validation),
       part(log.t_s, split, n), scaled(f.predicted_y_m, split, n, 1e3)});
  plot::SignalPanel pressure{"(b) chamber pressures", "p [bar]", {}};
  pressure.curves.push_back({"p1 measured", log.t_s, scaled(log.p1_pa, 0, n, 1e-5)});
  pressure.curves.push_back({"p1 model", log.t_s, scaled(f.predicted_pa_pa, 0, n, 1e-5)});
  pressure.curves.push_back({"p2 measured", log.t_s, scaled(log.p2_pa, 0, n, 1e-5)});
  pressure.curves.push_back({"p2 model", log.t_s, scaled(f.predicted_pb_pa, 0, n, 1e-5)});
  plot::SignalPanel error{"(c) measured - model", "y measured - model [mm]", {}};
  std::vector<double> residual(n);
  for (std::size_t k = 0; k < n; ++k) residual[k] = (log.y_m[k] - f.predicted_y_m[k]) * 1e3;
  error.curves.push_back({"residual", log.t_s, residual});
  plot::SignalPanel command{"(d) valve command", "u [V]", {}};
  command.curves.push_back({"u", log.t_s, log.u_v});
  plot::WriteSignalFigure(png, "identify, piston model: " + log.file.filename().string(),
                                {position, pressure, error, command});
}

void WritePistonDiagnostics(const std::filesystem::path& png, const LogSignals& log,
                            const PistonReport& r) {
  const PistonFit& f = r.fit;
  const std::size_t n = log.t_s.size();
  std::string full = "# t y_mm y_model_mm res_y_mm res_p1_kpa res_p2_kpa u_v\n";
  for (std::size_t k = 0; k < n; ++k) {
    full += Printf("%.9g %.9g %.9g %.6g %.6g %.6g %.6g\n", log.t_s[k], log.y_m[k] * 1e3,
                   f.predicted_y_m[k] * 1e3, (log.y_m[k] - f.predicted_y_m[k]) * 1e3,
                   (log.p1_pa[k] - f.predicted_pa_pa[k]) * 1e-3,
                   (log.p2_pa[k] - f.predicted_pb_pa[k]) * 1e-3, log.u_v[k]);
  }
  // the three largest command reversals (u changing sign), at least 1 s apart
  std::vector<std::pair<double, std::size_t>> reversals;
  for (std::size_t k = 1; k < n; ++k) {
    if (log.u_v[k] * log.u_v[k - 1] < 0.0) {
      reversals.emplace_back(-std::abs(log.u_v[k] - log.u_v[k - 1]), k);
    }
  }
  std::sort(reversals.begin(), reversals.end());
  std::vector<double> windows;
  for (const auto& [size, k] : reversals) {
    const double t = log.t_s[k];
    bool apart = true;
    for (double w : windows) apart = apart && std::abs(w - t) >= 1.0;
    if (apart) windows.push_back(t);
    if (windows.size() == 3) break;
  }
  while (windows.size() < 3) windows.push_back(log.t_s[n / 2]);
  std::string cost = "# delay_ms cost\n";
  for (const auto& [d, c] : f.delay_profile) cost += Printf("%.9g %.9g\n", d * 1e3, c);
  std::string est = "# index value_rel half_width_rel_percent name\n";
  const double tq = f.t_quantile;
  int index = 0;
  for (std::size_t i = 0; i < f.unknowns.size(); ++i) {
    const double v = EntryOf(f.values, i);
    est += Printf("%d 0 %.6g %s%s\n", index++,
                  v != 0.0 ? 100.0 * tq * EntryOf(f.std_error, i) / std::abs(v) : 0.0,
                  f.unknowns[i].name.c_str(), EntryOf(f.at_bound, i) ? "(bound)" : "");
  }
  est += Printf("%d 0 %.6g loop_delay_s%s\n", index,
                f.delay_s > 0.0 ? 100.0 * tq * f.delay_std_error_s / f.delay_s : 0.0,
                f.delay_at_bound ? "(bound)" : "");
  std::string script = plot::GnuplotPngTerminal(1500, 1300);
  script += "set output '" + png.filename().string() + "'\n";
  script += "set multiplot layout 3,3 title " +
            Printf("'identify, piston model: %s'", log.file.filename().c_str()) + "\n";
  script += "set termoption noenhanced\nset grid\nset key top left font ',8'\n";
  for (int w = 0; w < 3; ++w) {
    const double t0 = windows[static_cast<std::size_t>(w)] - 0.05;
    script += Printf(
        "set title 'reversal at %.3f s'\nset xlabel 't [s]'\nset ylabel 'y [mm]'\n"
        "set y2label 'u [V]'\nset y2tics\nset xrange [%.6f:%.6f]\n"
        "plot 'full.dat' u 1:2 w l lc 'black' t 'y measured', '' u 1:3 w l lc 'red' t 'y model', "
        "'' u 1:7 axes x1y2 w steps lc 'blue' t 'u'\n"
        "unset y2tics\nunset y2label\n",
        t0 + 0.05, t0, t0 + 0.35);
  }
  script += "set xrange [*:*]\nunset arrow\n";
  std::string arrows;
  for (const auto& [b, e] : f.segments) {
    arrows += Printf("set arrow from %.9g, graph 0 to %.9g, graph 1 nohead lc 'dark-green' dt 2\n",
                     log.t_s[b], log.t_s[b]);
  }
  script += arrows;
  script += "set title 'residual of y (green dashes: segment restarts)'\nset ylabel 'y - model [mm]'\n"
            "set xlabel 't [s]'\nplot 'full.dat' u 1:4 w l lc 'black' t 'y'\n";
  script += "set title 'residuals of the pressures'\nset ylabel 'p - model [kPa]'\n"
            "plot 'full.dat' u 1:5 w l lc 'red' t 'p1', '' u 1:6 w l lc 'blue' t 'p2'\n";
  script += "unset arrow\nset title 'the loop delay: cost of the fit at each delay tried'\n";
  script += "set xlabel 'delay [ms]'\nset ylabel 'fitted cost [-]'\nset logscale y\n";
  script += Printf(
      "set object 1 rect from %.6g, graph 0 to %.6g, graph 1 fc 'grey' fs transparent solid "
      "0.3 noborder\nset arrow from %.6g, graph 0 to %.6g, graph 1 nohead lc 'red'\n",
      (f.delay_s - tq * f.delay_std_error_s) * 1e3, (f.delay_s + tq * f.delay_std_error_s) * 1e3,
      f.delay_s * 1e3, f.delay_s * 1e3);
  script += "plot 'cost.dat' u 1:2 w lp pt 7 lc 'black' t 'profile (red: estimate, grey: 95 %)'\n";
  script += "unset logscale y\nunset object 1\nunset arrow\n";
  script += "set title 'estimates: 95 % interval relative to the value'\n";
  script += "set xlabel ''\nset ylabel 'half width [% of the value]'\nset logscale y\n";
  script += "set xrange [-0.5:6.5]\nset xtics rotate by -30 font ',8'\nset style fill solid 0.5\n";
  script += "plot 'estimates.dat' u 1:($3 > 0 ? $3 : 1e-3):xtic(4) w boxes lc 'blue' notitle\n";
  script += "unset multiplot\n";
  const std::filesystem::path dir = png.parent_path().empty() ? "." : png.parent_path();
  plot::RunGnuplotJob(dir, script,
                            {{"full.dat", full}, {"cost.dat", cost},
                             {"estimates.dat", est}},
                            {png.filename().string()});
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
  plot::SignalPanel position{"(a) piston position", "y [mm]", {}};
  position.curves.push_back({"y measured", log.t_s, mm(log.y_m, 0, n)});
  position.curves.push_back({Printf("model, fit part (NRMSE %.3f)", r.linear.nrmse_fit),
                             part(log.t_s, 0, split), mm(r.linear.predicted_y_m, 0, split)});
  position.curves.push_back({Printf("model, validation part (NRMSE %.3f)", r.linear.nrmse_validation),
                             part(log.t_s, split, n), mm(r.linear.predicted_y_m, split, n)});
  plot::SignalPanel error{"(b) measured - model", "measured - model [mm]", {}};
  std::vector<double> residual(n);
  for (std::size_t k = 0; k < n; ++k) residual[k] = (log.y_m[k] - r.linear.predicted_y_m[k]) * 1e3;
  error.curves.push_back({"residual", log.t_s, residual});
  plot::SignalPanel command{"(c) valve command", "u [V]", {}};
  command.curves.push_back({"u", log.t_s, log.u_v});
  plot::WriteSignalFigure(png, "identify: " + log.file.filename().string(),
                                {position, error, command});
}

}  // namespace pneumarm::identify
