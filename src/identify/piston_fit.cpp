#include "pneumarm/identify/piston_fit.hpp"

#include <ceres/ceres.h>
#include <gsl/gsl_cdf.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "pneumarm/control/loop_delay.hpp"
#include "pneumarm/identify/fit_uncertainty.hpp"
#include "pneumarm/identify/friction_fit.hpp"
#include "pneumarm/identify/friction_shape.hpp"
#include "pneumarm/identify/held_constants.hpp"
#include "pneumarm/identify/linear_fit.hpp"
#include "pneumarm/input_error.hpp"

#include "kept_jacobians.hpp"
#include "striped_loop.hpp"

namespace pneumarm::identify {
namespace {

// Ceres works on the unknowns divided by these, so that all are of order 1 (flow scale,
// dead zones, F_c [N], F_s - F_c [N], C_f [N s/m], the exhaust edges' ratio, the null
// offset [V], the chambers' polytropic exponent)
constexpr std::pair<const char*, double> kScales[] = {
    {"flow_gain_scale", 1.0},      {"dead_zone_positive_fraction", 0.05},
    {"dead_zone_negative_fraction", 0.05}, {"coulomb_n", 25.0},
    {"static_excess_n", 15.0},     {"viscous_n_s_per_m", 266.55},
    {"exhaust_edge_ratio", 1.0},   {"null_offset_v", 0.05},
    {"polytropic_exponent", 1.0},  {"spool_bandwidth_hz", 100.0},
    {"stribeck_velocity_m_per_s", 0.02}, {"stribeck_exponent", 1.0}};

double ScaleOf(const CalibrationUnknown& u) {
  for (const auto& [name, scale] : kScales) {
    if (u.name == name) return scale;
  }
  return 1.0;
}
// and on each segment's start velocity in units of this [m/s], its start pressures'
// corrections to the measured ones in units of this [Pa]
constexpr double kVelocityScale = 0.01;
constexpr double kPressureScale = 1e3;
// and on the loop delay in units of this [s]
constexpr double kDelayScale = 1e-3;
// the start parameters of a segment: velocity, chamber A and B pressure corrections
constexpr int kStartParameters = 3;
// rows a segment must have to be fitted or scored
constexpr std::size_t kMinSegmentRows = 10;
// a restart's start: each unknown's start times a factor within 1/this..this [-]
constexpr double kRestartSpread = 1.5;
// Gauss-Newton steps taken at most from a final fit's end that is not yet its minimum
// (kConvergedStepLength); a step that lowers the cost at none of 1, 1/2, 1/4, 1/8 of its
// length ends them too
constexpr int kMaxContinuations = 3;
// the delay's profile stops at the first rise past its least to above this times the
// least [-]: clearly past the minimum (the configured plant's 60 s log: 11 x at the
// period after the best, where the second rise's fit cost 9 passes over the fitted
// rows of the fit's 207)
constexpr double kProfileRise = 2.0;

// `count` indices spread evenly over 0..n-1 (all of them when n <= count)
std::vector<std::size_t> SpreadSegments(std::size_t n, std::size_t count) {
  std::vector<std::size_t> out;
  if (n <= count) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  for (std::size_t i = 0; i < count; ++i) {
    out.push_back(count == 1 ? 0 : (i * (n - 1) + (count - 1) / 2) / (count - 1));
  }
  return out;
}

std::string Format(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

// the profile with the (unscaled) unknowns applied, each clamped into its bounds: the
// numeric derivative's steps at a bound stay physical
pneumatics::ActuatorParams Applied(const pneumatics::ActuatorParams& base,
                                   const std::vector<CalibrationUnknown>& unknowns,
                                   const double* scaled) {
  std::vector<double> values(unknowns.size());
  for (std::size_t i = 0; i < unknowns.size(); ++i) {
    values[i] = std::clamp(scaled[i] * ScaleOf(unknowns[i]), unknowns[i].lower, unknowns[i].upper);
  }
  return ApplyUnknowns(base, unknowns, values);
}

// the weighted residuals of one segment: y, p_a, p_b, each over its channel's scale;
// parameters: the unknowns (scaled), the delay (scaled), the segment's start
struct SegmentCost {
  const LogSignals* log;
  const pneumatics::ActuatorParams* base;
  const std::vector<CalibrationUnknown>* unknowns;
  double mass_kg;
  std::size_t begin;
  std::size_t end;
  int steps_per_period;
  double max_delay_s;
  double y_scale_m;
  double p_scale_pa;
  double run_in_s;  // the energy model's chambers' run-in (PistonFitOptions) [s]
  // the last point evaluated and its residuals: Ceres asks for the same point twice in a
  // row (the bounded step's line search and then the candidate; the accepted candidate
  // and then its Jacobian's base point), and the segment's simulation is the whole cost
  // of an evaluation. The solve runs on one thread and the intervals' Jacobians give
  // each segment to one thread, so no two threads share a segment's cache
  mutable std::vector<double> last_point;
  mutable std::vector<double> last_residuals;
  mutable bool last_usable = false;

  bool operator()(double const* const* parameters, double* residuals) const {
    const std::size_t nu = unknowns->size();
    const std::size_t rows = 3 * (end - begin);
    const auto same_point = [&] {
      if (last_point.size() != nu + 1 + kStartParameters) return false;
      return std::equal(parameters[0], parameters[0] + nu, last_point.begin()) &&
             parameters[1][0] == last_point[nu] &&
             std::equal(parameters[2], parameters[2] + kStartParameters,
                        last_point.begin() + nu + 1);
    };
    if (same_point()) {
      std::copy(last_residuals.begin(), last_residuals.end(), residuals);
      return last_usable;
    }
    last_point.assign(parameters[0], parameters[0] + nu);
    last_point.push_back(parameters[1][0]);
    last_point.insert(last_point.end(), parameters[2], parameters[2] + kStartParameters);
    last_usable = Simulate(parameters, residuals);
    last_residuals.assign(residuals, residuals + rows);
    return last_usable;
  }

  bool Simulate(double const* const* parameters, double* residuals) const {
    const pneumatics::ActuatorParams p = Applied(*base, *unknowns, parameters[0]);
    const double delay = std::clamp(parameters[1][0] * kDelayScale, 0.0, max_delay_s);
    const std::size_t n = end - begin;
    std::vector<double> y(n), pa(n), pb(n);
    SimulatePistonSegment(p, mass_kg, *log, begin, end, steps_per_period, delay,
                          parameters[2][0] * kVelocityScale, y.data(), pa.data(), pb.data(),
                          parameters[2][1] * kPressureScale, parameters[2][2] * kPressureScale,
                          run_in_s);
    for (std::size_t k = 0; k < n; ++k) {
      residuals[3 * k] = (y[k] - log->y_m[begin + k]) / y_scale_m;
      residuals[3 * k + 1] = (pa[k] - log->p1_pa[begin + k]) / p_scale_pa;
      residuals[3 * k + 2] = (pb[k] - log->p2_pa[begin + k]) / p_scale_pa;
      if (!std::isfinite(residuals[3 * k]) || !std::isfinite(residuals[3 * k + 1]) ||
          !std::isfinite(residuals[3 * k + 2])) {
        return false;
      }
    }
    return true;
  }
};

}  // namespace

// [begin, end) cut into segments of `length` rows within each piece of the log (none
// across a gap); a short tail joins the piece's last segment
std::vector<std::pair<std::size_t, std::size_t>> Segments(const LogSignals& log, std::size_t begin,
                                                          std::size_t end, std::size_t length) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const auto& [pb, pe] : LogPieces(log)) {
    const std::size_t b0 = std::max(pb, begin), e0 = std::min(pe, end);
    if (b0 >= e0) continue;
    const std::size_t first = out.size();
    for (std::size_t b = b0; b < e0; b += length) {
      const std::size_t e = std::min(b + length, e0);
      if (e - b < kMinSegmentRows && out.size() > first) {
        out.back().second = e;
      } else if (e - b >= kMinSegmentRows) {
        out.emplace_back(b, e);
      }
    }
  }
  return out;
}

// the element at index n / 2 of the sorted values (the median of an odd count, the upper
// of the two middle ones of an even count); 0 for none
double UpperMedian(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// the pressure sensors' noise (NoiseStd), the lesser of the two chambers [Pa]
// the noise of a sampled signal: the median absolute second difference of the samples
// (a slope cancels), as a standard deviation (MAD / 0.6745 / sqrt 6); the signal's
// curvature adds to it [the signal's unit]
double NoiseStd(const std::vector<double>& v) {
  std::vector<double> d;
  for (std::size_t k = 1; k + 1 < v.size(); ++k) {
    d.push_back(std::abs(v[k + 1] - 2.0 * v[k] + v[k - 1]));
  }
  return UpperMedian(std::move(d)) / 0.6745 / std::sqrt(6.0);
}

double PressureNoise_pa(const LogSignals& log) {
  return std::min(NoiseStd(log.p1_pa), NoiseStd(log.p2_pa));
}

// the velocity at row k: slope of a least-squares line through rows k-5..k+5 [m/s]
double VelocityAt(const LogSignals& log, std::size_t k) {
  const std::size_t b = k >= 5 ? k - 5 : 0;
  const std::size_t e = std::min(k + 6, log.y_m.size());
  double st = 0.0, sy = 0.0, stt = 0.0, sty = 0.0;
  const double m = static_cast<double>(e - b);
  for (std::size_t i = b; i < e; ++i) {
    const double t = log.t_s[i] - log.t_s[k];
    st += t;
    sy += log.y_m[i];
    stt += t * t;
    sty += t * log.y_m[i];
  }
  const double den = m * stt - st * st;
  return den > 0.0 ? (m * sty - st * sy) / den : 0.0;
}

namespace {

double StdDev(const std::vector<double>& v, std::size_t begin, std::size_t end) {
  double mean = 0.0;
  for (std::size_t k = begin; k < end; ++k) mean += v[k];
  mean /= static_cast<double>(end - begin);
  double var = 0.0;
  for (std::size_t k = begin; k < end; ++k) var += (v[k] - mean) * (v[k] - mean);
  return std::sqrt(var / static_cast<double>(end - begin));
}

// NRMSE of both pressures pooled over [begin, end)
double PressureNrmse(const LogSignals& log, const std::vector<double>& pa,
                     const std::vector<double>& pb, std::size_t begin, std::size_t end) {
  double num = 0.0, den = 0.0;
  for (const auto& [meas, model] : {std::pair{&log.p1_pa, &pa}, std::pair{&log.p2_pa, &pb}}) {
    double mean = 0.0;
    for (std::size_t k = begin; k < end; ++k) mean += (*meas)[k];
    mean /= static_cast<double>(end - begin);
    for (std::size_t k = begin; k < end; ++k) {
      num += ((*meas)[k] - (*model)[k]) * ((*meas)[k] - (*model)[k]);
      den += ((*meas)[k] - mean) * ((*meas)[k] - mean);
    }
  }
  return den > 0.0 ? std::sqrt(num / den) : 0.0;
}

}  // namespace

std::vector<CalibrationUnknown> PistonUnknowns(const pneumatics::ActuatorParams& base) {
  const pneumatics::FrictionParams& f = base.friction;
  return {
      {"flow_gain_scale", "-", 0.05, 5.0, 1.0,
       "every valve conductance and k_q relative to the profile's; 0.05..5 spans the valve "
       "sizes of one port size up and down"},
      {"dead_zone_positive_fraction", "-", 0.0, 0.3, base.valve.dead_zone_fraction,
       "overlap toward P->A, a fraction of the half stroke: 0 (zero-lapped) to 30 %",
       BoundLimit::kLower},  // 0: a zero-lapped valve
      {"dead_zone_negative_fraction", "-", 0.0, 0.3, base.valve.dead_zone_negative_fraction,
       "overlap toward P->B, as the positive side", BoundLimit::kLower},
      {"coulomb_n", "N", 0.5, 300.0, f.coulomb_n,
       "sliding friction of the seals: up to 60 % of A * p_supply (482 N)"},
      {"static_excess_n", "N", 0.0, 300.0, std::max(f.static_n - f.coulomb_n, 0.0),
       "breakaway above sliding friction, F_s - F_c >= 0",
       BoundLimit::kLower},  // 0: no Stribeck excess, a seal that breaks away at F_c
      {"viscous_n_s_per_m", "N s/m", 0.0, 5000.0, f.viscous_n_s_per_m,
       "viscous friction: up to 19 x Table 1's C_f"},
  };
}

std::vector<CalibrationUnknown> PistonOptionalUnknowns(const pneumatics::ActuatorParams& base) {
  const pneumatics::ValveParams& v = base.valve;
  return {
      {"exhaust_edge_ratio", "-", 0.5, 2.0, v.exhaust_edge_ratio,
       "the exhaust edges' conductance over the supply edges' (pneumatics.valve's key and "
       "range)"},
      {"null_offset_v", "V", -0.25, 0.25, v.null_offset_v,
       "the command at which the spool is centred: +-0.25 V is the whole nominal overlap"},
      {"polytropic_exponent", "-", 1.0, 1.67, base.thermo.polytropic_exponent,
       "the chambers' polytropic exponent (the key's range: isothermal to a monatomic "
       "adiabat); a wall exchanging heat puts a chamber between 1 and 1.4, above it the "
       "exponent stands for a chamber balance the polytropic model lacks"},
      {"subsonic_index", "-", 0.3, 1.0, v.iso.subsonic_index,
       "the ISO 6358-1:2013 subsonic index m of every metering edge (the key's range)"},
      {"critical_pressure_ratio", "-", 0.2, 0.5, v.iso.critical_ratio,
       "the ISO 6358 critical pressure ratio b of every metering edge (spool valves' "
       "0.2-0.5, the key's declaration)"},
      {"leak_supply_scale", "-", 0.0, 5.0, 1.0,
       "each closed supply edge's leak conductance over the profile's, both as a share of the "
       "supply edge (the flow scale moves the leaks with the valve): 0, a spool that seals, to "
       "5 x (2.5 % of the full opening for config/robot.yaml's 0.51 %)",
       BoundLimit::kLower},  // 0: no leak
      {"leak_exhaust_scale", "-", 0.0, 5.0, 1.0,
       "each exhaust edge's leak conductance over the profile's, as the supply leak's (3.5 % "
       "of the full opening for config/robot.yaml's 0.69 %)",
       BoundLimit::kLower},
      StribeckUnknown(base).front(),
      {"stribeck_exponent", "-", 0.5, 3.0, base.friction.stribeck_exponent,
       "the Stribeck curve's shape delta in exp(-|v / v_s|^delta): the literature's 0.5-2 "
       "(1 the exponential, 2 the Gaussian) and beyond the Gaussian to 3"},
  };
}

std::vector<CalibrationUnknown> PistonCandidates(const pneumatics::ActuatorParams& base,
                                                 const PistonFitOptions& options,
                                                 double cost_ratio, CandidateRound round,
                                                 bool chain_friction) {
  std::vector<CalibrationUnknown> out;
  if (!options.optional_unknowns) return out;
  const bool polytropic = base.thermo.model == pneumatics::ThermoModel::kPolytropic;
  const bool iso = base.valve.flow_model == pneumatics::ValveFlowModel::kIso6358;
  const bool mismatched = cost_ratio > options.restart_cost_ratio;
  using Leaks = PistonFitOptions::Leaks;
  // a leak's scale, from a profile whose leak on that edge is above 0 (in either round)
  const auto profile_leak = [&](const std::string& name) {
    return (name == "leak_supply_scale" && base.valve.leak_conductance_supply_m3_per_s_pa > 0.0) ||
           (name == "leak_exhaust_scale" && base.valve.leak_conductance_exhaust_m3_per_s_pa > 0.0);
  };
  if (round == CandidateRound::kAfterStructure) {
    // the subsonic index's and the leaks' gated tries: in the structure kept, where its
    // fit does not describe the log
    const bool leaks_gated =
        iso && mismatched && options.optional_leaks == Leaks::kWhereMismatched;
    // the Stribeck curve's shape, asked for (friction_shape), with a dry-friction law the
    // chain fits
    const bool shape = options.friction_shape && mismatched && chain_friction &&
                       base.friction.model != pneumatics::FrictionModel::kViscous;
    for (CalibrationUnknown& u : PistonOptionalUnknowns(base)) {
      if ((u.name == "subsonic_index" && iso && mismatched &&
           options.optional_subsonic_index == PistonFitOptions::Tried::kAuto) ||
          ((u.name == "stribeck_velocity_m_per_s" || u.name == "stribeck_exponent") && shape) ||
          (profile_leak(u.name) && leaks_gated)) {
        out.push_back(std::move(u));
      }
    }
    return out;
  }
  const bool index_tried = options.optional_subsonic_index == PistonFitOptions::Tried::kOn;
  // the leaks: read by the ISO 6358 valve alone, scaled from a profile's leak above 0
  const bool leaks = iso && options.optional_leaks == Leaks::kAlways;
  for (CalibrationUnknown& u : PistonOptionalUnknowns(base)) {
    const bool tried =
        u.name == "exhaust_edge_ratio" ||
        (u.name == "null_offset_v" && options.optional_null_offset) ||
        (u.name == "polytropic_exponent" && options.optional_polytropic_exponent && polytropic) ||
        (u.name == "subsonic_index" && iso && index_tried) ||
        (u.name == "critical_pressure_ratio" && iso && options.optional_critical_ratio) ||
        (profile_leak(u.name) && leaks);
    if (tried) out.push_back(std::move(u));
  }
  return out;
}

PistonPrediction PredictPistonLog(const LogSignals& log, const pneumatics::ActuatorParams& p,
                                  double mass_kg, const PistonFitOptions& options) {
  if (log.p1_pa.empty() || log.p2_pa.empty()) {
    throw InputError(log.file.string() +
                     ": the log has no columns 'p1' and 'p2': the piston model's prediction "
                     "is scored on the chamber pressures as well as on y");
  }
  const std::size_t n = log.t_s.size();
  const std::size_t length =
      std::max<std::size_t>(kMinSegmentRows, std::llround(options.segment_s / log.period_s));
  const auto segments = Segments(log, 0, n, length);
  if (segments.empty()) {
    throw InputError(log.file.string() + ": too short for a segment of the piston model");
  }
  pneumatics::ActuatorParams simulated = p;
  if (options.substeps > 0) simulated.substeps = options.substeps;
  std::vector<double> y = log.y_m, pa = log.p1_pa, pb = log.p2_pa;  // uncovered rows: no error
  for (const auto& [b, e] : segments) {
    SimulatePistonSegment(simulated, mass_kg, log, b, e, options.steps_per_period, p.loop_delay_s,
                          VelocityAt(log, b), y.data() + b, pa.data() + b, pb.data() + b, 0.0,
                          0.0, options.energy_run_in_s);
  }
  PistonPrediction out;
  out.segments = segments.size();
  out.nrmse_y = Nrmse(log.y_m, y, 0, n);
  out.nrmse_p = PressureNrmse(log, pa, pb, 0, n);
  return out;
}

double LogMass_kg(const LogSignals& log) {
  if (log.mass_kg.empty()) {
    throw OptionError("", "mass_kg",
                      "is not given, and " + log.file.string() +
                          " has no column 'mE_steiner' (the equivalent mass the piston model "
                          "is simulated with)");
  }
  double sum = 0.0;
  for (double m : log.mass_kg) sum += m;
  const double mean = sum / static_cast<double>(log.mass_kg.size());
  if (!(mean > 0.0)) {
    throw InputError(log.file.string() + ": column 'mE_steiner' is not a positive mass");
  }
  return mean;
}

namespace {

// the rows of the chambers' run-in before row `begin`: run_in_s of the log, within the
// piece of the log that holds `begin` (none across a gap)
std::size_t ChamberRunInRows(const LogSignals& log, std::size_t begin, double run_in_s) {
  std::size_t piece_begin = 0;
  for (const auto& [pb, pe] : LogPieces(log)) {
    if (pb <= begin && begin < pe) piece_begin = pb;
  }
  const auto wanted = static_cast<std::size_t>(std::llround(run_in_s / log.period_s));
  return std::min(wanted, begin - piece_begin);
}

}  // namespace

void SimulatePistonSegment(const pneumatics::ActuatorParams& p, double mass_kg,
                           const LogSignals& log, std::size_t begin, std::size_t end,
                           int steps_per_period, double delay_s, double v0_m_per_s, double* y_m,
                           double* pa_pa, double* pb_pa, double pa_correction_pa,
                           double pb_correction_pa, double run_in_s) {
  const double limit = p.valve.max_command_v;
  const std::size_t rows = log.u_v.size();
  const auto u_at = [&](std::size_t row) { return std::clamp(log.u_v[row], -limit, limit); };
  // the energy model's chambers run in over the rows [first, begin) (ChamberRunInRows);
  // the polytropic model's temperature follows its pressure: none
  const std::size_t first =
      p.thermo.model == pneumatics::ThermoModel::kEnergy && run_in_s > 0.0
          ? begin - ChamberRunInRows(log, begin, run_in_s)
          : begin;
  // the commands on their way to the valve: from the one in force at the first row
  // simulated (issued at or before t_first - delay; the log's first before its start)
  const double t_begin = log.t_s[begin];
  const double t_first = log.t_s[first];
  std::size_t next = first;
  while (next > 0 && log.t_s[next] + delay_s > t_first) --next;
  control::LoopDelay delay(delay_s, control::LoopDelay::CapacityFor(delay_s, 0.5 * log.period_s));
  delay.Reset(u_at(next));
  ++next;
  // issues every command that reaches the valve before t_s
  const auto issue_until = [&](double t_s) {
    while (next < rows && log.t_s[next] + delay_s < t_s) {
      delay.Push(log.t_s[next], u_at(next));
      ++next;
    }
  };
  const double stroke = pneumatics::Stroke_m(p.cylinder);
  double y = log.y_m[begin];
  double v = v0_m_per_s;
  // the measured state: pressures, the spool at its command, the bristle at the force
  // balance (as far as the dry friction reaches), temperatures as the gas's process
  // left them
  pneumatics::ActuatorState s = pneumatics::InitialState(p);
  if (first < begin) {
    // the run-in: the chambers' energy balance driven by the log itself, the command
    // through the same delay, the piston along the measured positions (each row's
    // interval at the mean velocity between them: the volumes follow the log exactly)
    // and the pressures held to the measured ones at each row (the mass balance's
    // error, not the temperature's, is what the measurement corrects); one physics
    // step per row (Advance sub-steps the chambers within it); from the measured
    // pressures at the supply's temperature. Only the temperatures are carried to the
    // segment's start: the rest of the state starts there as without a run-in
    s.temperature_a_k = pneumatics::ProcessTemperature_k(p.thermo, log.p1_pa[first]);
    s.temperature_b_k = pneumatics::ProcessTemperature_k(p.thermo, log.p2_pa[first]);
    issue_until(t_first + 1e-9 * log.period_s);
    s.spool = pneumatics::SpoolReference(p.valve, delay.At(t_first));
    for (std::size_t k = first; k < begin; ++k) {
      s.pressure_a_pa = log.p1_pa[k];
      s.pressure_b_pa = log.p2_pa[k];
      const double h = log.t_s[k + 1] - log.t_s[k];
      issue_until(log.t_s[k + 1]);
      const double u = delay.Mean(log.t_s[k], log.t_s[k + 1]);
      const double vk = (log.y_m[k + 1] - log.y_m[k]) / h;
      s = pneumatics::Advance(p, s, u, log.y_m[k], vk, h).state;
    }
    const double ta_k = s.temperature_a_k, tb_k = s.temperature_b_k;
    s = pneumatics::InitialState(p);
    s.temperature_a_k = ta_k;
    s.temperature_b_k = tb_k;
  }
  s.pressure_a_pa = log.p1_pa[begin] + pa_correction_pa;
  s.pressure_b_pa = log.p2_pa[begin] + pb_correction_pa;
  if (first == begin) {
    // the gas at those pressures as the plant's process left it (polytropic: T follows
    // p; the energy model without a run-in: the supply's temperature)
    s.temperature_a_k = pneumatics::ProcessTemperature_k(p.thermo, s.pressure_a_pa);
    s.temperature_b_k = pneumatics::ProcessTemperature_k(p.thermo, s.pressure_b_pa);
  }
  issue_until(t_begin + 1e-9 * log.period_s);
  s.spool = pneumatics::SpoolReference(p.valve, delay.At(t_begin));
  if (p.friction.model == pneumatics::FrictionModel::kLuGre) {
    const double g = pneumatics::StribeckCurve_n(p.friction, v);
    const double drive =
        p.cylinder.area_m2 * (s.pressure_a_pa - s.pressure_b_pa) - p.friction.viscous_n_s_per_m * v;
    s.bristle_m = std::clamp(drive, -g, g) / p.friction.bristle_stiffness_n_per_m;
  }
  // the state the last pneumatic step left, for the position it assumed the piston
  // would reach (pneumatics::StateAtPosition, the simulator's coupling)
  pneumatics::ActuatorState held = s;
  double assumed = y;
  for (std::size_t k = begin; k < end; ++k) {
    s = pneumatics::StateAtPosition(p, held, assumed, y, v);
    y_m[k - begin] = y;
    pa_pa[k - begin] = s.pressure_a_pa;
    pb_pa[k - begin] = s.pressure_b_pa;
    if (k + 1 == end) break;
    // the row's own interval, in equal physics steps
    const double t0 = log.t_s[k];
    const double h = (log.t_s[k + 1] - t0) / static_cast<double>(steps_per_period);
    for (int j = 0; j < steps_per_period; ++j) {
      const double ts = t0 + j * h;
      issue_until(ts + h);
      const double u = delay.Mean(ts, ts + h);
      if (j > 0) s = pneumatics::StateAtPosition(p, held, assumed, y, v);
      // as the simulator steps: the pneumatic step moves the piston at the step's start
      // velocity; the rigid step, semi-implicit Euler as MuJoCo's, the velocity from the
      // force at the step's start, the position with the new velocity
      const double a = pneumatics::PistonForce_n(p, s, v) / mass_kg;
      held = pneumatics::Advance(p, s, u, y, v, h).state;
      assumed = pneumatics::StepAssumedEnd_m(y, v, h);
      double v_next = v + h * a;
      double y_next = y + h * v_next;
      if (y_next <= 0.0 || y_next >= stroke) {
        y_next = std::clamp(y_next, 0.0, stroke);
        v_next = 0.0;
      }
      y = y_next;
      v = v_next;
    }
  }
}

namespace {

// the row splits of the mismatch term (identify/fit_uncertainty), each segment's rows
// in two: position against pressure residuals; rows of the measured speed below its
// median against above (the friction's law); of the command's magnitude below its
// median against above (the valve near its overlap against open); extending against
// retracting (the two sides of the valve and seals)
constexpr int kRowSplitCount = 4;
const char* const kRowSplits[kRowSplitCount] = {"position_vs_pressures", "slow_vs_fast_rows",
                                                "small_vs_large_commands",
                                                "extending_vs_retracting"};

// what a stage's intervals are computed from (FitIntervals), at the point where its fit
// ended: per fitted segment the information and score of all its rows and of each part
// of the row splits, its cost, and its kept Jacobians (the point, the residuals and the
// Jacobians there: the seed of a fit of more unknowns, and what the held-constants part
// is computed from, for the fit that is reported alone: WithHeldPart)
struct StageEnd {
  pneumatics::ActuatorParams start;  // the profile the segments were simulated with
  double y_scale_m = 0.0;            // the residuals' scales (SegmentCost) [m]
  double p_scale_pa = 0.0;           // [Pa]
  std::size_t parameters = 0;        // the problem's parameters, the segments' starts included
  std::vector<ClusterScore> whole;
  std::vector<std::array<std::pair<ClusterScore, ClusterScore>, kRowSplitCount>> row_parts;
  std::vector<double> segment_cost;
  std::vector<char> evaluated;  // the segment's Jacobian evaluated (its scores are of it)
  std::vector<KeptJacobians> kept;
  bool held = false;  // the held-constants part computed (WithHeldPart)
};

// one stage's fit and its end
struct Stage {
  PistonFit fit;
  StageEnd end;
};

// the held-constants part (identify/held_constants): each constant the fit holds, its
// profile stepped by HeldStep (one standard deviation), one more pass over the fitted
// rows each
struct Held {
  const HeldConstant* constant;
  pneumatics::ActuatorParams profile;
  std::pair<double, double> range_in_steps;  // the stated range about the value, in steps
};

// the interval section of a stage: the residuals' variance, the free parameters'
// sandwich, jackknife and mismatch parts, the minima's part and, where given, the held
// constants' (`held` and per fitted segment each one's step score), into `fit`'s
// intervals and standard errors (its values, bounds, cost and residuals set before)
void FitIntervals(PistonFit* out, const StageEnd& end, const std::vector<Held>& held,
                  const std::vector<std::vector<HeldStepScore>>& held_scores) {
  PistonFit& fit = *out;
  const int nu = static_cast<int>(fit.unknowns.size());
  const int kP = nu + 1;  // the unknowns and the delay
  const std::size_t segments = end.whole.size();
  std::vector<double> scale(nu);
  for (int i = 0; i < nu; ++i) scale[i] = ScaleOf(fit.unknowns[i]);
  const auto& whole = end.whole;
  const auto& row_parts = end.row_parts;
  double cost = 0.0;
  std::vector<std::size_t> used;
  for (std::size_t s = 0; s < segments; ++s) {
    if (!end.evaluated[s]) continue;
    cost += end.segment_cost[s];
    used.push_back(s);
  }
  const double m = static_cast<double>(fit.residuals);
  const double dof = m - static_cast<double>(end.parameters);
  const double sigma2 = dof > 0.0 ? 2.0 * cost / dof : 0.0;
  fit.residual_std = std::sqrt(sigma2);
  // the unknowns on a bound are held there: the covariance is of the free ones
  std::vector<bool> free(kP);
  for (int i = 0; i < nu; ++i) free[i] = !fit.at_bound[i];
  free[nu] = !fit.delay_at_bound;
  fit.std_error.assign(nu, 0.0);
  fit.std_error_white.assign(nu, 0.0);
  std::vector<int> index;
  for (int i = 0; i < kP; ++i) {
    if (free[i]) index.push_back(i);
  }
  const int q = static_cast<int>(index.size());
  // the free parameters' rows and columns of a segment's information and score
  const auto free_part = [&](const ClusterScore& c) {
    ClusterScore out{Eigen::MatrixXd(q, q), Eigen::VectorXd(q)};
    for (int i = 0; i < q; ++i) {
      out.score(i) = c.score(index[i]);
      for (int j = 0; j < q; ++j) out.information(i, j) = c.information(index[i], index[j]);
    }
    return out;
  };
  std::vector<ClusterScore> whole_free;
  std::vector<DataSplit> splits(kRowSplitCount);
  std::vector<bool> early;
  for (std::size_t s : used) {
    whole_free.push_back(free_part(whole[s]));
    for (int k = 0; k < kRowSplitCount; ++k) {
      splits[k].first.push_back(free_part(row_parts[s][k].first));
      splits[k].second.push_back(free_part(row_parts[s][k].second));
      splits[k].group.push_back(0);
    }
    early.push_back(2 * s < segments);
  }
  for (int k = 0; k < kRowSplitCount; ++k) splits[k].name = kRowSplits[k];
  splits.push_back(SplitOfClusters("first_vs_second_half", whole_free, early));
  if (q == 0 || used.size() < 2) splits.clear();
  const FitUncertainty u = EstimateFitUncertainty(whole_free, splits);
  // the held constants' parts (free parameters; the shifts then back to all kP)
  std::vector<std::vector<HeldStepScore>> held_free(held.size());
  std::vector<std::pair<double, double>> held_ranges;
  for (const Held& h : held) held_ranges.push_back(h.range_in_steps);
  for (std::size_t s : used) {
    for (std::size_t c = 0; c < held.size(); ++c) {
      HeldStepScore free_score = held_scores[s][c];
      if (free_score.cross.size() != kP) continue;
      free_score.cross.resize(q);
      for (int i = 0; i < q; ++i) free_score.cross(i) = held_scores[s][c].cross(index[i]);
      held_free[c].push_back(std::move(free_score));
    }
  }
  std::vector<HeldConstantPart> held_parts;
  if (q > 0 && used.size() >= 2) {
    held_parts = EstimateHeldParts(whole_free, held_free, held_ranges, sigma2);
    for (std::size_t c = 0; c < held_parts.size(); ++c) {
      HeldConstantPart& part = held_parts[c];
      for (PistonFit::HeldSpread& h : fit.held_constants) {
        if (h.key != held[c].constant->key) continue;
        const double step = HeldStep(h.value, h.lower, h.upper);
        h.log_value = h.value + part.data_step * step;
        h.log_std_dev = std::sqrt(part.data_variance) * std::abs(step);
        h.combined_value = h.value + part.mean * step;
        h.combined_std_dev = std::sqrt(part.variance) * std::abs(step);
      }
      Eigen::VectorXd shift = Eigen::VectorXd::Zero(kP);
      for (int i = 0; i < q; ++i) shift(index[i]) = part.shift(i);
      part.shift = std::move(shift);
    }
  }
  // back to all kP parameters (the held ones: zero)
  const auto full = [&](const Eigen::MatrixXd& c, double k) {
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(kP, kP);
    for (int i = 0; i < q && c.rows() == q; ++i) {
      for (int j = 0; j < q; ++j) out(index[i], index[j]) = k * c(i, j);
    }
    return out;
  };
  const Eigen::MatrixXd robust = full(u.sandwich, 1.0), white = full(u.white, sigma2);
  // the multiple-minima part: the minima of the first fit and its restarts (the first
  // stage's unknowns are the first of every stage's; an unknown it lacks, and so the
  // same in all, adds nothing) whose costs lie within the noise of the least's
  std::vector<FitMinimum> found;
  for (const PistonFit::Minimum& mm : fit.minima) {
    FitMinimum f{mm.cost, Eigen::VectorXd::Zero(kP)};
    for (int i = 0; i < nu && i < static_cast<int>(mm.values.size()); ++i) {
      f.theta(i) = mm.values[i] / scale[i];
    }
    f.theta(nu) = mm.delay_s / kDelayScale;
    found.push_back(std::move(f));
  }
  fit.minima_tolerance = MinimaCostTolerance(
      m > 0.0 ? 2.0 * fit.noise_floor_cost / m : 0.0);
  const MinimaSpread minima = EstimateMinimaSpread(found, fit.minima_tolerance);
  fit.minima_within = minima.within;
  fit.minima_nearest_outside = minima.nearest_outside;
  const double g = static_cast<double>(used.size());
  if (q > 0 && used.size() >= 2) fit.t_quantile = gsl_cdf_tdist_Pinv(0.975, g - 1.0);
  const auto scale_of = [&](int i) { return i < nu ? scale[i] : kDelayScale; };
  const auto se = [&](const Eigen::MatrixXd& c, int i) {
    const double v = c(i, i) * scale_of(i) * scale_of(i);
    return v > 0.0 ? std::sqrt(v) : 0.0;
  };
  // one estimate's interval and its parts, from the variances of a linear combination
  // `w` of the parameters (scaled units) [the estimate's unit]
  std::vector<std::string> held_keys;
  for (std::size_t c = 0; c < held_parts.size(); ++c) held_keys.push_back(held[c].constant->key);
  const auto parts_of = [&](const Eigen::VectorXd& w) {
    return IntervalPartsOf(w, u, index, minima, held_parts, held_keys);
  };
  fit.interval.clear();
  for (int i = 0; i < kP; ++i) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(kP);
    w(i) = scale_of(i);
    fit.interval.push_back(parts_of(w));
  }
  for (int i = 0; i < nu; ++i) {
    fit.std_error[i] = se(robust, i);
    fit.std_error_white[i] = se(white, i);
  }
  fit.delay_std_error_s = se(robust, nu);
  fit.delay_std_error_white_s = se(white, nu);
  fit.correlation.assign(kP, std::vector<double>(kP, 0.0));
  for (int i = 0; i < kP; ++i) {
    for (int j = 0; j < kP; ++j) {
      const double d = robust(i, i) * robust(j, j);
      fit.correlation[i][j] = i == j ? 1.0 : d > 0.0 ? robust(i, j) / std::sqrt(d) : 0.0;
    }
  }
  // F_s = F_c + (F_s - F_c), with the covariance of the two (found by their names)
  {
    fit.static_n = 0.0;
    Eigen::VectorXd w = Eigen::VectorXd::Zero(kP);
    for (int i = 0; i < nu; ++i) {
      if (fit.unknowns[i].name == "coulomb_n" || fit.unknowns[i].name == "static_excess_n") {
        fit.static_n += fit.values[i];
        w(i) = scale[i];
      }
    }
    fit.static_interval = parts_of(w);
    fit.static_std_error_n = fit.static_interval.sandwich;
  }
}

// one fit of `unknowns` (and the delay, and the segments' starts): from the profile's
// values with the delay profiled and restarts when `from` is null; else the final fit
// alone from `from`'s estimates, delay and starts (an unknown `from` lacks starts at
// the profile's value). Its end keeps each fitted segment's Jacobians at the point
// where the fit ended; `seed`, where given, is those of `from`'s fit, whose unknowns are
// the first of `unknowns`: the fit then starts at their point to the bit and takes their
// columns there (SeededJacobianCost; `seed` must outlive the call). Its intervals lack
// the held-constants part (WithHeldPart)
Stage FitStage(const LogSignals& log, const pneumatics::ActuatorParams& base, double mass_kg,
               const PistonFitOptions& options, std::vector<CalibrationUnknown> unknowns,
               const PistonFit* from, const std::vector<KeptJacobians>* seed = nullptr) {
  const std::string where = log.file.string() + ": ";
  if (log.p1_pa.empty() || log.p2_pa.empty()) {
    throw InputError(where +
                     "the log has no columns 'p1' and 'p2': the piston model is fitted "
                     "to the chamber pressures as well as to y");
  }
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg)) {
    throw InputError(where + "the equivalent mass must be a positive number of kg, not " +
                     Format(mass_kg));
  }
  if (options.steps_per_period < 1) {
    throw InputError(where + "steps per period must be at least 1");
  }
  const std::size_t n = log.t_s.size();
  PistonFit fit;
  fit.unknowns = std::move(unknowns);
  const int nu = static_cast<int>(fit.unknowns.size());
  std::vector<double> scale(nu);
  for (int i = 0; i < nu; ++i) scale[i] = ScaleOf(fit.unknowns[i]);
  fit.mass_kg = mass_kg;
  fit.segment_samples =
      std::max<std::size_t>(kMinSegmentRows, std::llround(options.segment_s / log.period_s));
  fit.fit_samples =
      static_cast<std::size_t>((1.0 - options.validation_fraction) * static_cast<double>(n));
  const auto fit_segments = Segments(log, 0, fit.fit_samples, fit.segment_samples);
  const auto validation_segments = Segments(log, fit.fit_samples, n, fit.segment_samples);
  if (fit_segments.size() < 2 || validation_segments.empty()) {
    throw InputError(where + "too short for the piston model: " + std::to_string(n) +
                     " rows make " + std::to_string(fit_segments.size()) + " fitted segments of " +
                     Format(options.segment_s) + " s and " +
                     std::to_string(validation_segments.size()) +
                     " held out; it needs at least 2 and 1");
  }
  const std::size_t segments = fit_segments.size();
  const double y_scale = std::max(StdDev(log.y_m, 0, fit.fit_samples), 1e-4);
  const double p_scale =
      std::max({StdDev(log.p1_pa, 0, fit.fit_samples), StdDev(log.p2_pa, 0, fit.fit_samples), 1e3});

  pneumatics::ActuatorParams start = base;
  if (options.substeps > 0) start.substeps = options.substeps;
  std::vector<double> theta(nu);
  for (int i = 0; i < nu; ++i) {
    double value = fit.unknowns[i].start;
    for (std::size_t j = 0; from != nullptr && j < from->unknowns.size(); ++j) {
      if (from->unknowns[j].name == fit.unknowns[i].name) value = from->values[j];
    }
    theta[i] = value / scale[i];
  }
  std::array<double, 1> delay{from != nullptr ? from->delay_s / kDelayScale : 0.0};
  // per segment: start velocity, pressure corrections (scaled)
  std::vector<std::array<double, kStartParameters>> v0(segments);
  for (std::size_t s = 0; s < segments; ++s) {
    v0[s] = {VelocityAt(log, fit_segments[s].first) / kVelocityScale, 0.0, 0.0};
    if (from != nullptr && from->starts.size() == segments) {
      const SegmentStart& st = from->starts[s];
      v0[s] = {st.velocity_m_per_s / kVelocityScale, st.pa_shift_pa / kPressureScale,
               st.pb_shift_pa / kPressureScale};
    }
  }

  // started where the seed's fit ended, to the bit (`from`'s estimates, delay and starts
  // are those rounded through their units)
  const bool seeded = from != nullptr && seed != nullptr && seed->size() == segments;
  for (std::size_t s = 0; seeded && s < segments; ++s) {
    const std::vector<double>& x = (*seed)[s].point;
    const std::size_t shared = x.size() - 1 - kStartParameters;
    if (x.empty() || shared > theta.size()) continue;
    std::copy(x.begin(), x.begin() + shared, theta.begin());
    delay[0] = x[shared];
    std::copy(x.begin() + shared + 1, x.end(), v0[s].begin());
  }

  // the cost functions are shared by the full problem and the coarse one, a few
  // segments spread over the fitted part on which the delay is profiled
  // set while the profile's solve is in its last iteration (LastStepJacobian)
  bool unused_jacobians = false;
  std::vector<std::unique_ptr<JacobianKeptCost>> costs;
  for (std::size_t s = 0; s < segments; ++s) {
    auto* functor = new SegmentCost{&log, &start, &fit.unknowns, mass_kg, fit_segments[s].first,
                                    fit_segments[s].second, options.steps_per_period,
                                    options.max_delay_s, y_scale, p_scale,
                                    options.energy_run_in_s, {}, {}, false};
    auto cost =
        std::make_unique<ceres::DynamicNumericDiffCostFunction<SegmentCost, ceres::FORWARD>>(
            functor);
    cost->AddParameterBlock(nu);
    cost->AddParameterBlock(1);
    cost->AddParameterBlock(kStartParameters);
    cost->SetNumResiduals(static_cast<int>(3 * (fit_segments[s].second - fit_segments[s].first)));
    std::unique_ptr<ceres::CostFunction> inner = std::move(cost);
    if (seeded && !(*seed)[s].point.empty()) {
      inner = std::make_unique<SeededJacobianCost>(std::move(inner), &(*seed)[s]);
    }
    costs.push_back(std::make_unique<JacobianKeptCost>(std::move(inner), &unused_jacobians));
  }
  const std::vector<std::size_t> coarse_segments =
      SpreadSegments(segments, static_cast<std::size_t>(std::max(options.coarse_segments, 1)));
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::Problem coarse(problem_options);
  // each segment's start parameters enter its residual block only: they are eliminated
  // first (Schur complement), the unknowns' 7 x 7 system is what is factorised
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  auto coarse_ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (std::size_t s = 0; s < segments; ++s) {
    problem.AddResidualBlock(costs[s].get(), nullptr, {theta.data(), delay.data(), v0[s].data()});
    ordering->AddElementToGroup(v0[s].data(), 0);
  }
  for (std::size_t s : coarse_segments) {
    coarse.AddResidualBlock(costs[s].get(), nullptr, {theta.data(), delay.data(), v0[s].data()});
    coarse_ordering->AddElementToGroup(v0[s].data(), 0);
  }
  for (auto* o : {ordering.get(), coarse_ordering.get()}) {
    o->AddElementToGroup(theta.data(), 1);
    o->AddElementToGroup(delay.data(), 1);
  }
  for (ceres::Problem* pr : {&problem, &coarse}) {
    for (int i = 0; i < nu; ++i) {
      pr->SetParameterLowerBound(theta.data(), i, fit.unknowns[i].lower / scale[i]);
      pr->SetParameterUpperBound(theta.data(), i, fit.unknowns[i].upper / scale[i]);
    }
  }
  // the profile holds the delay at each value tried
  coarse.SetParameterBlockConstant(delay.data());

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_SCHUR;
  // one thread: Ceres sums the residual blocks' costs and the Schur complement's
  // contributions in the order its threads finish, so on two threads the same log gave
  // estimates that differed in the fourth digit run to run; the intervals' Jacobians
  // below are parallel over segments in a fixed order instead
  solver.num_threads = 1;
  solver.parameter_tolerance = 1e-7;
  // the projected line search that keeps the bounded steps useful interpolates the cost
  // alone: the default (cubic) asks for a gradient, a whole numeric Jacobian, at every
  // trial step
  solver.line_search_interpolation_type = ceres::QUADRATIC;
  ceres::Solver::Summary summary;
  // `last_jacobian`: whether the Jacobian at the end is used (the final fit's, by the
  // intervals), else it is not computed where the solve ends at its iteration limit
  const auto solve = [&](ceres::Problem& pr,
                         const std::shared_ptr<ceres::ParameterBlockOrdering>& o, int iterations,
                         double function_tolerance, bool last_jacobian) {
    solver.linear_solver_ordering = o;
    solver.max_num_iterations = iterations;
    solver.function_tolerance = function_tolerance;
    LastStepJacobian last(iterations, &unused_jacobians);
    solver.callbacks.clear();
    if (!last_jacobian) solver.callbacks.push_back(&last);
    ceres::Solve(solver, &pr, &summary);
    solver.callbacks.clear();
    fit.iterations += static_cast<int>(summary.iterations.size()) - 1;
    return summary.IsSolutionUsable() ? summary.final_cost
                                      : std::numeric_limits<double>::infinity();
  };

  // the loop delay by its profile: at each delay tried, the unknowns and the coarse
  // segments' starts are fitted (from the previous delay's fit, profile_screen_iterations)
  // and the delay of least fitted cost is kept, its fit then continued
  // (profile_iterations). A cost compared at fixed parameters favours the delay they were
  // fitted at, since the gain and the segments' start corrections absorb part of a delay
  // (docs/identify.md). Whole periods first, then the half periods beside the best; the
  // final fit then frees the delay from there.
  struct Point {
    std::vector<double> theta;
    std::vector<std::array<double, kStartParameters>> starts;
  };
  const auto save = [&] { return Point{theta, v0}; };
  const auto restore = [&](const Point& x) {
    theta = x.theta;
    v0 = x.starts;
  };
  const double period = log.period_s;
  const double step = period / options.steps_per_period;
  const double max_delay = options.max_delay_s;
  // one fit from the unknowns' present values: the delay's profile, then the final
  // fit from its best; returns the final fit's cost
  // the final fit, all segments, the delay free from `best` (within a period of it: the
  // profile found its basin)
  const auto final_fit_at = [&](double best, double start_scaled) {
    delay[0] = start_scaled;
    problem.SetParameterLowerBound(delay.data(), 0, std::max(0.0, best - period) / kDelayScale);
    problem.SetParameterUpperBound(delay.data(), 0,
                                   std::min(max_delay, best + period) / kDelayScale);
    return solve(problem, ordering, options.max_iterations, options.function_tolerance, true);
  };
  const auto profile_and_fit = [&]() {
    double best = 0.0;
    double best_cost = std::numeric_limits<double>::infinity();
    Point best_point = save();
    std::vector<std::pair<double, double>>& profile = fit.delay_profile;
    profile.clear();
    const auto profiled = [&](double d) {
      for (const auto& [x, c] : profile) {
        if (std::abs(x - d) < 1e-3 * step) return true;
      }
      return false;
    };
    const auto profile_at = [&](double d) {
      if (d < -1e-12 || d > max_delay + 1e-12 || profiled(d))
        return std::numeric_limits<double>::quiet_NaN();
      delay[0] = std::clamp(d, 0.0, max_delay) / kDelayScale;
      ++fit.delays_tried;
      const double c =
          solve(coarse, coarse_ordering, options.profile_screen_iterations, 1e-6, false);
      profile.emplace_back(d, c);
      if (c < best_cost) {
        best_cost = c;
        best = d;
        best_point = save();
      }
      return c;
    };
    // whole periods up from 0 until the profile has risen at two periods in a row past
    // its least, or once to more than kProfileRise times it (one minimum in
    // 0..max_delay_s, which is shorter than the excitation's bits: a longer delay only
    // shifts the response further from the log). The fits past the best serve its
    // choice alone (the half periods start from the best's fit), so stopping early
    // changes nothing unless a deeper minimum lay beyond such a rise
    double before = 0.0;
    for (int k = 0, rises = 0; k * period <= max_delay + 1e-12 && rises < 2; ++k) {
      const double c = profile_at(k * period);
      rises = k * period > best && c > before ? rises + 1 : 0;
      before = c;
      if (rises > 0 && c > kProfileRise * best_cost) break;
    }
    // then the half periods beside the best: the final fit frees the delay within a
    // period of it (halving further to a physics step cost 4 coarse fits more and moved
    // nothing the final fit does not)
    {
      const double centre = best;
      for (double d : {centre - 0.5 * period, centre + 0.5 * period}) {
        restore(best_point);
        profile_at(d);
      }
    }
    // the best delay's fit continued at its delay to profile_iterations: the final fit
    // starts from a fit at the delay the profile chose (the profile keeps the ranking's
    // costs, all of the same iterations)
    restore(best_point);
    delay[0] = best / kDelayScale;
    if (!(solve(coarse, coarse_ordering, options.profile_iterations, 1e-6, false) <= best_cost)) {
      restore(best_point);
    }
    std::sort(profile.begin(), profile.end());
    return final_fit_at(best, best / kDelayScale);
  };
  // seeded from an earlier fit: its delay's basin is known, the final fit alone
  double final_cost =
      from != nullptr ? final_fit_at(from->delay_s, seeded ? delay[0] : from->delay_s / kDelayScale)
                      : profile_and_fit();
  if (from != nullptr) {
    fit.delay_profile = from->delay_profile;
    fit.delays_tried = from->delays_tried;
    fit.iterations += from->iterations;
    fit.cost_ratio_first = from->cost_ratio_first;
    fit.restarts = from->restarts;
    fit.restart_kept = from->restart_kept;
    fit.minima = from->minima;
    fit.continuations = from->continuations;
  }

  // a fit far above the noise floor is a local minimum or a model that does not describe
  // the log: it is restarted from seeded starts spread about the profile's (each
  // unknown times a log-uniform factor in 1/kRestartSpread..kRestartSpread, within its
  // bounds), and the fit of least cost is kept
  const double rows = static_cast<double>(problem.NumResiduals()) / 3.0;
  const double y_noise = NoiseStd(log.y_m), p_noise = PressureNoise_pa(log);
  fit.noise_floor_cost =
      0.5 * rows *
      (y_noise * y_noise / (y_scale * y_scale) + 2.0 * p_noise * p_noise / (p_scale * p_scale));
  // a minimum's record: its cost and estimates
  const auto minimum_at = [&](double c) {
    PistonFit::Minimum out;
    out.cost = c;
    for (int i = 0; i < nu; ++i) {
      out.values.push_back(std::clamp(theta[i] * scale[i], fit.unknowns[i].lower,
                                      fit.unknowns[i].upper));
    }
    out.delay_s = std::clamp(delay[0] * kDelayScale, 0.0, options.max_delay_s);
    return out;
  };
  if (from == nullptr) {
    fit.cost_ratio_first = fit.noise_floor_cost > 0.0 ? final_cost / fit.noise_floor_cost : 0.0;
    fit.minima.push_back(minimum_at(final_cost));
  }
  if (from == nullptr && options.restarts > 0 &&
      final_cost > options.restart_cost_ratio * fit.noise_floor_cost) {
    struct Kept {
      Point point;
      double delay;
      std::vector<std::pair<double, double>> profile;
    };
    Kept kept{save(), delay[0], fit.delay_profile};
    double kept_cost = final_cost;
    std::mt19937_64 rng(options.restart_seed);
    std::uniform_real_distribution<double> spread(-std::log(kRestartSpread),
                                                  std::log(kRestartSpread));
    for (int r = 0; r < options.restarts; ++r) {
      for (int i = 0; i < nu; ++i) {
        const CalibrationUnknown& u = fit.unknowns[i];
        // an unknown that starts at 0 (no breakaway above sliding) starts at a tenth of
        // its scale instead
        const double origin = u.start > 0.0 ? u.start : 0.1 * scale[i];
        theta[i] = std::clamp(origin * std::exp(spread(rng)), u.lower, u.upper) / scale[i];
      }
      for (std::size_t s = 0; s < segments; ++s) {
        v0[s] = {VelocityAt(log, fit_segments[s].first) / kVelocityScale, 0.0, 0.0};
      }
      ++fit.restarts;
      const double c = profile_and_fit();
      fit.minima.push_back(minimum_at(c));
      if (c < kept_cost) {
        kept_cost = c;
        kept = Kept{save(), delay[0], fit.delay_profile};
        fit.restart_kept = r + 1;
      }
    }
    restore(kept.point);
    delay[0] = kept.delay;
    fit.delay_profile = kept.profile;
    final_cost = kept_cost;
  }

  // the information and the scores per segment, each segment's start eliminated: of all
  // its rows, and of each part of the row splits of the mismatch term apart (kRowSplits)
  const int kP = nu + 1;  // the unknowns and the delay
  // the measured speed and the command's magnitude at each row, their medians over the
  // fitted rows
  const std::size_t fitted_end = fit_segments.back().second;
  std::vector<double> speed(fitted_end, 0.0), velocity(fitted_end, 0.0);
  for (std::size_t k = 0; k < fitted_end; ++k) {
    const std::size_t a = k > 0 ? k - 1 : k, b = std::min(k + 1, fitted_end - 1);
    velocity[k] = b > a ? (log.y_m[b] - log.y_m[a]) / (log.t_s[b] - log.t_s[a]) : 0.0;
    speed[k] = std::abs(velocity[k]);
  }
  std::vector<double> command(log.u_v.begin(), log.u_v.begin() + fitted_end);
  for (double& c : command) c = std::abs(c);
  const double median_speed = UpperMedian(speed), median_command = UpperMedian(command);
  std::vector<ClusterScore> whole(segments);
  std::vector<ClusterStartStep> start_steps(segments);
  std::vector<std::array<std::pair<ClusterScore, ClusterScore>, kRowSplitCount>> row_parts(
      segments);
  std::vector<double> segment_cost(segments, 0.0);
  std::vector<char> evaluated(segments, 0);
  const auto jacobians_of = [&](std::size_t s) {
    const int m = costs[s]->num_residuals();
    Eigen::VectorXd r(m);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jt(m, nu),
        jd(m, 1), jb(m, kStartParameters);
    const double* parameters[] = {theta.data(), delay.data(), v0[s].data()};
    double* jacobians[] = {jt.data(), jd.data(), jb.data()};
    if (!costs[s]->Evaluate(parameters, r.data(), jacobians)) return;
    Eigen::MatrixXd jp(m, kP);
    jp << jt, jd;
    const Eigen::MatrixXd jbd = jb;
    whole[s] = EliminatedScore(jp, jbd, r);
    start_steps[s] = StartStepOf(jp, jbd, r);
    // the residuals interleave y, p_a, p_b row by row
    const std::size_t begin = fit_segments[s].first;
    for (int split = 0; split < kRowSplitCount; ++split) {
      std::vector<bool> first(m);
      for (int i = 0; i < m; ++i) {
        const std::size_t k = begin + static_cast<std::size_t>(i / 3);
        switch (split) {
          case 0: first[i] = i % 3 == 0; break;
          case 1: first[i] = speed[k] < median_speed; break;
          case 2: first[i] = command[k] < median_command; break;
          default: first[i] = velocity[k] > 0.0; break;
        }
      }
      row_parts[s][split] = SplitResiduals(jp, jbd, r, first);
    }
    segment_cost[s] = 0.5 * r.squaredNorm();
    evaluated[s] = 1;
  };
  const auto jacobians_of_all = [&] {
    std::fill(evaluated.begin(), evaluated.end(), 0);
    RunStriped(segments, options.threads, jacobians_of);
  };
  jacobians_of_all();
  // the fit has converged where the Gauss-Newton step from its end, over the parameters
  // off their bounds (the delay's within a period of the profile's best included),
  // moves no estimate by more than kConvergedStepLength of its standard error
  // (GaussNewtonStepLength, the noise floor's variance per residual). Levenberg-
  // Marquardt in the friction's flat valley can stop on its iteration limit (or its
  // relative tolerance) many standard errors short of the minimum along it, its damped
  // steps short however often it is solved again: the Gauss-Newton step from there
  // reaches it (docs/identify.md, "Coverage of the intervals"). Such an end is moved by
  // that step (the segments' starts by their back substitution, the whole halved until
  // the cost falls), at most kMaxContinuations times, the Jacobians evaluated anew at
  // each point reached (the intervals are of the last)
  const double noise_per_residual =
      problem.NumResiduals() > 0 ? 2.0 * fit.noise_floor_cost / problem.NumResiduals() : 0.0;
  // the parameters off their bounds, and the segments' information and scores over them
  const auto off_bounds = [&] {
    std::vector<int> off;
    for (int i = 0; i < kP; ++i) {
      const double* block = i < nu ? theta.data() : delay.data();
      const int j = i < nu ? i : 0;
      const double lo = problem.GetParameterLowerBound(block, j);
      const double hi = problem.GetParameterUpperBound(block, j);
      const double span = hi - lo;
      if (block[j] > lo + 1e-6 * span && block[j] < hi - 1e-6 * span) off.push_back(i);
    }
    return off;
  };
  const auto scores_over = [&](const std::vector<int>& off) {
    std::vector<ClusterScore> part;
    const int k = static_cast<int>(off.size());
    for (std::size_t s = 0; s < segments; ++s) {
      if (!evaluated[s]) continue;
      ClusterScore c{Eigen::MatrixXd(k, k), Eigen::VectorXd(k)};
      for (int a = 0; a < k; ++a) {
        c.score(a) = whole[s].score(off[a]);
        for (int b = 0; b < k; ++b) c.information(a, b) = whole[s].information(off[a], off[b]);
      }
      part.push_back(std::move(c));
    }
    return part;
  };
  const auto final_step = [&] {
    const std::vector<int> off = off_bounds();
    return off.empty() ? 0.0 : GaussNewtonStepLength(scores_over(off), noise_per_residual);
  };
  // the cost at the parameters' present values, summed in the segments' order
  const auto cost_here = [&] {
    std::vector<double> part(segments, std::numeric_limits<double>::infinity());
    RunStriped(segments, options.threads, [&](std::size_t s) {
      Eigen::VectorXd r(costs[s]->num_residuals());
      const double* parameters[] = {theta.data(), delay.data(), v0[s].data()};
      if (costs[s]->Evaluate(parameters, r.data(), nullptr)) part[s] = 0.5 * r.squaredNorm();
    });
    double c = 0.0;
    for (double x : part) c += x;
    return c;
  };
  // one Gauss-Newton step of the parameters off their bounds and of the segments'
  // starts (each segment's back substitution), halved until the cost falls
  const auto gauss_newton_step = [&] {
    const std::vector<int> off = off_bounds();
    if (off.empty()) return false;
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(off.size(), off.size());
    Eigen::VectorXd g = Eigen::VectorXd::Zero(off.size());
    for (const ClusterScore& c : scores_over(off)) {
      h += c.information;
      g += c.score;
    }
    const Eigen::VectorXd delta = -h.completeOrthogonalDecomposition().solve(g);
    const Point here = save();
    const double delay_here = delay[0];
    for (double share = 1.0; share >= 0.125; share *= 0.5) {
      Eigen::VectorXd full = Eigen::VectorXd::Zero(kP);  // over all kP, held ones 0
      for (std::size_t a = 0; a < off.size(); ++a) {
        double* block = off[a] < nu ? theta.data() : delay.data();
        const int j = off[a] < nu ? off[a] : 0;
        const double moved = std::clamp(block[j] + share * delta(static_cast<Eigen::Index>(a)),
                                        problem.GetParameterLowerBound(block, j),
                                        problem.GetParameterUpperBound(block, j));
        full(off[a]) = moved - block[j];
        block[j] = moved;
      }
      for (std::size_t s = 0; s < segments; ++s) {
        if (!evaluated[s]) continue;
        const Eigen::VectorXd db = start_steps[s].Step(full);
        for (int k = 0; k < kStartParameters && k < db.size(); ++k) v0[s][k] += db(k);
      }
      const double c = cost_here();
      if (c < final_cost) {
        final_cost = c;
        return true;
      }
      restore(here);
      delay[0] = delay_here;
    }
    return false;
  };
  fit.final_step_length = final_step();
  // not in the optional unknowns' trial fit (seeded): it judges them from the fit
  // without them, and a candidate nearly degenerate with others (the null offset with
  // the dead zones) lets the steps move them far for a small fall of the cost, from
  // where the fit of those switched on then starts
  int steps = 0;
  // the steps' trials are compared with the cost evaluated here, as they are: the
  // segments' costs kept with their Jacobians at this point, summed in their order as
  // cost_here sums them (evaluated anew only where a segment's Jacobian failed)
  if (seed == nullptr && fit.final_step_length > kConvergedStepLength) {
    if (std::find(evaluated.begin(), evaluated.end(), 0) == evaluated.end()) {
      final_cost = 0.0;
      for (double c : segment_cost) final_cost += c;
    } else {
      final_cost = cost_here();
    }
  }
  while (seed == nullptr && fit.final_step_length > kConvergedStepLength &&
         steps < kMaxContinuations && gauss_newton_step()) {
    ++steps;
    jacobians_of_all();
    fit.final_step_length = final_step();
  }
  fit.continuations += steps;
  if (from == nullptr && steps > 0 &&
      static_cast<std::size_t>(fit.restart_kept) < fit.minima.size()) {
    fit.minima[static_cast<std::size_t>(fit.restart_kept)] = minimum_at(final_cost);
  }
  fit.cost_ratio = fit.noise_floor_cost > 0.0 ? final_cost / fit.noise_floor_cost : 0.0;
  fit.cost_mismatch = fit.cost_ratio > options.restart_cost_ratio;
  fit.converged = std::isfinite(final_cost) && fit.final_step_length <= kConvergedStepLength;
  fit.delay_s = std::clamp(delay[0] * kDelayScale, 0.0, max_delay);
  fit.delay_steps = static_cast<int>(std::lround(fit.delay_s / step));
  fit.delay_at_bound = fit.delay_s <= 1e-6 * max_delay || fit.delay_s >= max_delay * (1 - 1e-6);
  fit.values.assign(nu, 0.0);
  fit.at_bound.assign(nu, false);
  for (int i = 0; i < nu; ++i) {
    const CalibrationUnknown& u = fit.unknowns[i];
    fit.values[i] = std::clamp(theta[i] * scale[i], u.lower, u.upper);
    const double span = u.upper - u.lower;
    fit.at_bound[i] =
        fit.values[i] <= u.lower + 1e-6 * span || fit.values[i] >= u.upper - 1e-6 * span;
  }
  fit.cost = final_cost;
  fit.residuals = static_cast<std::size_t>(problem.NumResiduals());
  Stage out;
  StageEnd& end = out.end;
  end.start = start;
  end.y_scale_m = y_scale;
  end.p_scale_pa = p_scale;
  end.parameters = static_cast<std::size_t>(problem.NumParameters());
  end.whole = std::move(whole);
  end.row_parts = std::move(row_parts);
  end.segment_cost = std::move(segment_cost);
  end.evaluated = std::move(evaluated);
  end.kept.assign(segments, KeptJacobians{});
  for (std::size_t s = 0; s < segments; ++s) costs[s]->TakeKept(&end.kept[s]);
  // the intervals without the held-constants part: that is computed for the fit that is
  // reported alone (WithHeldPart)
  FitIntervals(&fit, end, {}, {});
  fit.params = Applied(base, fit.unknowns, theta.data());
  const pneumatics::ActuatorParams simulated = Applied(start, fit.unknowns, theta.data());
  fit.params.loop_delay_s = fit.delay_s;

  // the segments' starts against the measured state and the sensors' noise
  fit.pressure_noise_pa = PressureNoise_pa(log);
  for (std::size_t s = 0; s < segments; ++s) {
    SegmentStart st;
    st.begin = fit_segments[s].first;
    st.t_s = log.t_s[st.begin];
    st.velocity_m_per_s = v0[s][0] * kVelocityScale;
    st.pa_shift_pa = v0[s][1] * kPressureScale;
    st.pb_shift_pa = v0[s][2] * kPressureScale;
    st.mismatch = std::max(std::abs(st.pa_shift_pa), std::abs(st.pb_shift_pa)) >
                  kStartShiftNoiseMultiple * fit.pressure_noise_pa;
    fit.mismatched_starts += st.mismatch;
    fit.starts.push_back(st);
  }
  fit.start_mismatch = static_cast<double>(fit.mismatched_starts) >
                       kStartMismatchShare * static_cast<double>(segments);

  // the prediction over the whole log, segment by segment from the measured state
  fit.predicted_y_m.assign(n, 0.0);
  fit.predicted_pa_pa.assign(n, 0.0);
  fit.predicted_pb_pa.assign(n, 0.0);
  fit.segments = fit_segments;
  fit.segments.insert(fit.segments.end(), validation_segments.begin(), validation_segments.end());
  fit.fitted_segments = segments;
  for (std::size_t s = 0; s < fit.segments.size(); ++s) {
    // the fitted segments from their fitted starts, the held-out ones from the measured
    const bool fitted = s < segments;
    const auto [b, e] = fit.segments[s];
    const double vs = fitted ? v0[s][0] * kVelocityScale : VelocityAt(log, b);
    SimulatePistonSegment(simulated, mass_kg, log, b, e, options.steps_per_period, fit.delay_s, vs,
                          fit.predicted_y_m.data() + b, fit.predicted_pa_pa.data() + b,
                          fit.predicted_pb_pa.data() + b, fitted ? v0[s][1] * kPressureScale : 0.0,
                          fitted ? v0[s][2] * kPressureScale : 0.0, options.energy_run_in_s);
  }
  // rows in no segment (a piece too short for one) keep the measurement: no residual
  std::vector<char> covered(n, 0);
  for (const auto& [b, e] : fit.segments) std::fill(covered.begin() + b, covered.begin() + e, 1);
  for (std::size_t k = 0; k < n; ++k) {
    if (!covered[k]) {
      fit.predicted_y_m[k] = log.y_m[k];
      fit.predicted_pa_pa[k] = log.p1_pa[k];
      fit.predicted_pb_pa[k] = log.p2_pa[k];
    }
  }
  const std::size_t fit_end = fit_segments.back().second;
  const std::size_t validation_begin = validation_segments.front().first;
  fit.nrmse_y_fit = Nrmse(log.y_m, fit.predicted_y_m, 0, fit_end);
  fit.nrmse_y_validation = Nrmse(log.y_m, fit.predicted_y_m, validation_begin, n);
  fit.nrmse_p_validation =
      PressureNrmse(log, fit.predicted_pa_pa, fit.predicted_pb_pa, validation_begin, n);
  out.fit = std::move(fit);
  return out;
}

// the constants `start`'s models read that no unknown of `unknowns` sets (HeldConstants;
// those counted only where the fit does not describe the log, only where `mismatched`),
// each one's spread into `spreads`; those of a spread each with its stepped profile
std::vector<Held> HeldOf(const pneumatics::ActuatorParams& start,
                         const std::vector<CalibrationUnknown>& unknowns, bool mismatched,
                         std::vector<PistonFit::HeldSpread>* spreads) {
  std::vector<Held> held;
  spreads->clear();
  for (const HeldConstant& c : HeldConstants()) {
    if (!IsHeld(c, start, unknowns)) continue;
    if (c.only_where_mismatched && !mismatched) continue;
    const double value = HeldValue(c, start);
    const auto [lower, upper] = HeldRange(c, value);
    PistonFit::HeldSpread spread{c.key, c.unit, value, lower, upper,
                                 HeldStdDev(value, lower, upper), c.source};
    spreads->push_back(spread);
    if (!(spread.std_dev > 0.0)) continue;  // no spread: no part
    const double step = HeldStep(value, lower, upper);
    Held h{&c, start, {(lower - value) / step, (upper - value) / step}};
    c.field(h.profile) += step;
    held.push_back(std::move(h));
  }
  return held;
}

// the held-constants part of a stage's intervals, once, for a fit that is reported: per
// fitted segment, at the point where the fit ended, the residuals simulated with each
// held constant stepped (one pass over the fitted rows each), their change's score from
// the kept Jacobians (HeldStepScoreOf); then the intervals again with the part. The
// kept Jacobians are released after
void WithHeldPart(const LogSignals& log, const PistonFitOptions& options, Stage* stage) {
  PistonFit& fit = stage->fit;
  StageEnd& end = stage->end;
  if (end.held) return;
  // the fit above the restart threshold: it does not describe the log
  const bool mismatched = fit.cost > options.restart_cost_ratio * fit.noise_floor_cost;
  const std::vector<Held> held = HeldOf(end.start, fit.unknowns, mismatched, &fit.held_constants);
  const std::size_t segments = end.whole.size();
  const int nu = static_cast<int>(fit.unknowns.size());
  const int kP = nu + 1;
  std::vector<std::vector<HeldStepScore>> held_scores(segments);
  RunStriped(segments, options.threads, [&](std::size_t s) {
    held_scores[s].assign(held.size(), HeldStepScore{});
    const KeptJacobians& k = end.kept[s];
    if (!end.evaluated[s] || k.jacobians.size() != 3) return;
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const int m = static_cast<int>(k.residuals.size());
    const Eigen::Map<const RowMajor> jt(k.jacobians[0].data(), m, nu), jd(k.jacobians[1].data(), m, 1),
        jb(k.jacobians[2].data(), m, kStartParameters);
    const Eigen::VectorXd r = Eigen::Map<const Eigen::VectorXd>(k.residuals.data(), m);
    Eigen::MatrixXd jp(m, kP);
    jp << jt, jd;
    const Eigen::MatrixXd jbd = jb;
    const double* parameters[] = {k.point.data(), k.point.data() + nu, k.point.data() + nu + 1};
    const auto [begin, stop] = fit.segments[s];
    for (std::size_t c = 0; c < held.size(); ++c) {
      const SegmentCost changed{&log,  &held[c].profile, &fit.unknowns, fit.mass_kg, begin, stop,
                                options.steps_per_period, options.max_delay_s, end.y_scale_m,
                                end.p_scale_pa, options.energy_run_in_s, {}, {}, false};
      Eigen::VectorXd rc(m);
      if (changed.Simulate(parameters, rc.data())) {
        held_scores[s][c] = HeldStepScoreOf(jp, jbd, r, rc - r);
      }
    }
  });
  FitIntervals(&fit, end, held, held_scores);
  end.held = true;
  end.kept = {};
}

// the unknowns of `fit` and `extra`, in that order
std::vector<CalibrationUnknown> Joined(std::vector<CalibrationUnknown> a,
                                       const std::vector<CalibrationUnknown>& extra) {
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// the decision on `candidate`, the extended fit's unknown i: switched on where its
// cluster-robust 95 % interval excludes the profile's value (a Wald test at 5 % on the
// sandwich covariance), not where it is on a bound
OptionalUnknown OptionalDecision(const CalibrationUnknown& candidate, const PistonFit& extended,
                                 std::size_t i) {
  OptionalUnknown d;
  d.name = candidate.name;
  d.unit = candidate.unit;
  d.default_value = candidate.start;
  d.value = extended.values[i];
  d.std_error = extended.std_error[i];
  d.ci95_low = d.value - extended.t_quantile * d.std_error;
  d.ci95_high = d.value + extended.t_quantile * d.std_error;
  d.at_bound = extended.at_bound[i];
  d.switched_on = !d.at_bound && d.std_error > 0.0 &&
                  (d.ci95_low > d.default_value || d.ci95_high < d.default_value);
  d.reason = d.at_bound ? "at its bound: not identified by this log"
             : d.switched_on
                 ? "its 95 % interval excludes the profile's " + Format(d.default_value)
                 : "its 95 % interval holds the profile's " + Format(d.default_value) +
                       ": the log does not support it";
  return d;
}

// `first` with `candidates` freed at once from its end (the final fit alone; seeded by
// its kept Jacobians where it still has them: its first Jacobian the fit's last but for
// the candidates' columns), then each judged by its cluster-robust 95 % interval:
// switched on where it excludes the profile's value (a Wald test at 5 % on the sandwich
// covariance; docs/identify.md); the fit of those switched on, with the decisions
Stage WithCandidatesJudged(const LogSignals& log, const pneumatics::ActuatorParams& base,
                           double mass_kg, const PistonFitOptions& options, Stage first,
                           const std::vector<CalibrationUnknown>& candidates) {
  const PistonFit& fit = first.fit;
  const std::vector<KeptJacobians>* seed = first.end.kept.empty() ? nullptr : &first.end.kept;
  Stage extended_stage =
      FitStage(log, base, mass_kg, options, Joined(fit.unknowns, candidates), &fit, seed);
  const PistonFit& extended = extended_stage.fit;
  std::vector<OptionalUnknown> decisions;
  std::vector<CalibrationUnknown> chosen;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const OptionalUnknown d = OptionalDecision(candidates[c], extended, fit.unknowns.size() + c);
    if (d.switched_on) chosen.push_back(candidates[c]);
    decisions.push_back(d);
  }
  // the white-noise likelihood's BIC of the extended fit against the base one, for the
  // report: every residual counted as independent (it is not: they correlate along each
  // segment), k ln N - N ln(cost_base / cost_extended)
  const double n_res = static_cast<double>(extended.residuals);
  const double delta_bic_white =
      fit.cost > 0.0 && extended.cost > 0.0
          ? static_cast<double>(candidates.size()) * std::log(n_res) -
                n_res * std::log(fit.cost / extended.cost)
          : 0.0;
  Stage out;
  if (chosen.empty()) {
    const int iterations = extended.iterations;
    out = std::move(first);
    out.fit.iterations = iterations;
  } else if (chosen.size() == candidates.size()) {
    out = std::move(extended_stage);
  } else {
    out = FitStage(log, base, mass_kg, options, Joined(fit.unknowns, chosen), &extended);
  }
  out.fit.optional = std::move(decisions);
  out.fit.optional_delta_bic_white = delta_bic_white;
  return out;
}

// the structure record's part of the profile's own structure: asked, its name, and the
// profile's fit's cost and segments
void NoteProfileStructure(StructureChoice* choice, const pneumatics::ActuatorParams& base,
                          const PistonFit& fit) {
  choice->asked = true;
  choice->profile = StructureName(StructureOf(base));
  choice->profile_cost = fit.cost;
  choice->profile_cost_ratio = fit.cost_ratio;
  choice->segments = fit.fitted_segments;
}

// the whole chain's fit of `unknowns` and the delay in the profile's structure, then
// the optional candidates (WithCandidatesJudged)
Stage FitProfileStructure(const LogSignals& log, const pneumatics::ActuatorParams& base,
                          double mass_kg, const PistonFitOptions& options,
                          std::vector<CalibrationUnknown> unknowns) {
  Stage first = FitStage(log, base, mass_kg, options, std::move(unknowns), nullptr);
  // the candidates, the leaks among them where this fit stays above restart_cost_ratio x
  // the noise floor (PistonFitOptions::optional_leaks)
  const std::vector<CalibrationUnknown> candidates =
      PistonCandidates(base, options, first.fit.cost_ratio);
  if (candidates.empty()) return first;
  return WithCandidatesJudged(log, base, mass_kg, options, std::move(first), candidates);
}

// the candidates tried only where the fit with the others, in the structure kept, does
// not describe the log (the subsonic index's kAuto and the leaks' kWhereMismatched:
// PistonCandidates' round kAfterStructure at that fit's cost),
// judged as the others from its end in that structure, their decisions after the
// others'. Judged with the others instead, on the model class's unequal-edges log (the
// exhaust ratio 0.6 against the profile's 1, the fit without candidates 64 x the floor)
// m was switched on at 0.538 [0.506, 0.571] against the plant's 0.5; and in the
// profile's polytropic gas it stands for the chambers' energy balance (reference rig 0:
// 0.743 there, 0.614 in the energy balance kept, the rig's 0.576)
Stage WithGatedCandidates(const LogSignals& log, const pneumatics::ActuatorParams& base,
                          double mass_kg, const PistonFitOptions& options, Stage stage) {
  if (!options.optional_unknowns) return stage;
  PistonFit& fit = stage.fit;
  pneumatics::ActuatorParams structured = base;
  for (const StructureTrial& t : fit.structure.trials) {
    if (t.name == fit.structure.kept) structured = WithStructure(base, t.structure);
  }
  // the Stribeck curve's shape only where the friction is the chain's (F_c fitted, not
  // held at the mechanical fit's)
  const bool chain_friction =
      std::any_of(fit.unknowns.begin(), fit.unknowns.end(),
                  [](const CalibrationUnknown& u) { return u.name == "coulomb_n"; });
  const std::vector<CalibrationUnknown> gated = PistonCandidates(
      structured, options, fit.cost_ratio, CandidateRound::kAfterStructure, chain_friction);
  if (gated.empty()) return stage;
  std::vector<OptionalUnknown> decisions = std::move(fit.optional);
  const double delta_bic_white = fit.optional_delta_bic_white;
  StructureChoice structure = std::move(fit.structure);
  Stage out = WithCandidatesJudged(log, structured, mass_kg, options, std::move(stage), gated);
  decisions.insert(decisions.end(), out.fit.optional.begin(), out.fit.optional.end());
  out.fit.optional = std::move(decisions);
  out.fit.optional_delta_bic_white = delta_bic_white;
  out.fit.structure = std::move(structure);
  return out;
}

// the structure step: each structure other than the profile's (StructureCandidates)
// fitted once from where `fit` ended (the final fit alone, its delay and the segments'
// starts; its unknowns, the polytropic exponent dropped where the gas is the energy
// balance, and those the structure frees at the profile's values), then the rule
// (ChooseStructure). Both parts changed is tried only where one part alone lowered the
// cost, and from that part's fit of least cost. The kept structure's fit replaces `fit`
Stage WithStructureChosen(const LogSignals& log, const pneumatics::ActuatorParams& base,
                          double mass_kg, const PistonFitOptions& options, Stage profile) {
  StructureChoice choice;
  choice.tried = true;
  choice.profile_cost_before = profile.fit.cost;
  // the profile's own structure continued from its end first: a fit stopped short of its
  // minimum (its iteration limit, a bound) would credit every trial with the rest of its
  // descent (the unequal-edges test's fit: 64 x the noise floor, every structure 65-73 %
  // lower before this)
  {
    Stage continued = FitStage(log, base, mass_kg, options, profile.fit.unknowns, &profile.fit);
    if (continued.fit.cost < profile.fit.cost) {
      continued.fit.optional = std::move(profile.fit.optional);
      continued.fit.optional_delta_bic_white = profile.fit.optional_delta_bic_white;
      profile = std::move(continued);
    } else {
      profile.fit.iterations = continued.fit.iterations;  // its own and the continuation's
    }
  }
  const PistonFit& fit = profile.fit;
  NoteProfileStructure(&choice, base, fit);
  const std::vector<PistonStructure> candidates = StructureCandidates(base);
  std::vector<Stage> fits;
  int iterations = fit.iterations;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const PistonStructure& structure = candidates[c];
    StructureTrial trial;
    trial.name = StructureName(structure);
    trial.structure = structure;
    trial.parameters = StructureParameters(base, structure);
    const PistonFit* from = &fit;
    if (c + 1 == candidates.size()) {  // both parts: from the better of the two alone
      from = nullptr;
      for (std::size_t i = 0; i < fits.size(); ++i) {
        if (fits[i].fit.cost < fit.cost && (from == nullptr || fits[i].fit.cost < from->cost)) {
          from = &fits[i].fit;
        }
      }
      if (from == nullptr) {
        trial.delta_bic = std::numeric_limits<double>::infinity();
        trial.skipped = "not fitted: neither part alone lowers the cost";
        choice.trials.push_back(trial);
        fits.emplace_back();
        break;
      }
    }
    std::vector<CalibrationUnknown> unknowns;
    for (const CalibrationUnknown& u : fit.unknowns) {
      if (u.name == "polytropic_exponent" && structure.gas == pneumatics::ThermoModel::kEnergy) {
        continue;
      }
      unknowns.push_back(u);
    }
    const std::vector<CalibrationUnknown> freed = StructureUnknowns(base, structure);
    unknowns = Joined(std::move(unknowns), freed);
    Stage tried_stage = FitStage(log, WithStructure(base, structure), mass_kg, options,
                                 std::move(unknowns), from);
    // its freed unknowns' intervals are reported, the held part with them
    WithHeldPart(log, options, &tried_stage);
    const PistonFit& tried = tried_stage.fit;
    iterations += tried.iterations - from->iterations;
    trial.cost = tried.cost;
    trial.cost_ratio = tried.cost_ratio;
    trial.delay_s = tried.delay_s;
    trial.delta_bic = StructureDeltaBic(fit.cost, tried.cost, choice.segments, trial.parameters);
    for (const CalibrationUnknown& u : freed) {
      for (std::size_t i = 0; i < tried.unknowns.size(); ++i) {
        if (tried.unknowns[i].name != u.name) continue;
        const double half = tried.t_quantile *
                            (i < tried.interval.size() ? tried.interval[i].total : tried.std_error[i]);
        trial.estimates.push_back({u.name, u.unit, tried.values[i], tried.values[i] - half,
                                   tried.values[i] + half, tried.at_bound[i], u.lower, u.upper});
      }
    }
    for (std::size_t i = 0; i < tried.unknowns.size(); ++i) {
      if (tried.at_bound[i]) trial.on_bound.push_back(tried.unknowns[i].name);
      if (tried.at_bound[i] && OnPhysicalLimit(tried.unknowns[i], tried.values[i])) {
        trial.on_limit.push_back(tried.unknowns[i].name);
      }
    }
    choice.trials.push_back(trial);
    fits.push_back(std::move(tried_stage));
  }
  const int kept = ChooseStructure(&choice);
  Stage out;
  if (kept < 0) {
    out = std::move(profile);
  } else {
    out = std::move(fits[static_cast<std::size_t>(kept)]);
    out.fit.optional = profile.fit.optional;
    out.fit.optional_delta_bic_white = profile.fit.optional_delta_bic_white;
  }
  out.fit.iterations = iterations;
  out.fit.structure = std::move(choice);
  return out;
}

// the whole chain's fit (FitProfileStructure), then, where options.structure asks and
// that fit does not describe the log (its cost above restart_cost_ratio x the noise
// floor), the model's structure chosen from the log, then the gated candidates
// (WithGatedCandidates); the held-constants part of the intervals of the fit it returns
// (WithHeldPart), the one fit of the chain's stages that is reported whole
PistonFit FitChain(const LogSignals& log, const pneumatics::ActuatorParams& base, double mass_kg,
                   const PistonFitOptions& options, std::vector<CalibrationUnknown> unknowns) {
  Stage stage = FitProfileStructure(log, base, mass_kg, options, std::move(unknowns));
  PistonFit& fit = stage.fit;
  if (options.structure && fit.cost_ratio <= options.restart_cost_ratio) {
    NoteProfileStructure(&fit.structure, base, fit);
    fit.structure.kept = fit.structure.profile;
    fit.structure.reason = "none tried: the profile's describes the log (cost " +
                           Format(fit.cost_ratio) + " x the noise floor, at most " +
                           Format(options.restart_cost_ratio) + ")";
  } else if (options.structure) {
    stage = WithStructureChosen(log, base, mass_kg, options, std::move(stage));
  }
  stage = WithGatedCandidates(log, base, mass_kg, options, std::move(stage));
  WithHeldPart(log, options, &stage);
  return std::move(stage.fit);
}

// the index of the unknown named `name` in `list`; list.size() where none is
std::size_t IndexOfUnknown(const std::vector<CalibrationUnknown>& list, const std::string& name) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i].name == name) return i;
  }
  return list.size();
}

// records in `fit` where its friction came from: the mechanical fit's figures and its
// Stribeck decision (where it made one), the source named `source`
void NoteFrictionSource(PistonFit* fit, const FrictionFit& friction, const std::string& source) {
  if (!friction.stribeck.name.empty()) fit->optional.push_back(friction.stribeck);
  fit->friction_from = source;
  fit->friction_cost_ratio = friction.cost_ratio;
  fit->friction_nrmse_y = friction.nrmse_y;
  fit->friction_segments = friction.segments;
  fit->friction_curve = friction.stribeck_curve;
}

// the chain's fit of the valve with the friction held at the mechanical fit's: the
// friction's estimates and intervals put in, in PistonUnknowns' order (the optional
// unknowns switched on, then the Stribeck velocity if the mechanical fit kept it, after)
PistonFit WithFriction(PistonFit fit, const FrictionFit& friction,
                       const pneumatics::ActuatorParams& base, const std::string& source) {
  const std::size_t nu = fit.unknowns.size();
  const IntervalParts delay = nu < fit.interval.size() ? fit.interval[nu] : IntervalParts{};
  PistonFit out = fit;
  out.unknowns.clear();
  out.values.clear();
  out.std_error.clear();
  out.std_error_white.clear();
  out.at_bound.clear();
  out.interval.clear();
  const auto take = [&out](const CalibrationUnknown& u, double value, double se, double white,
                           bool bound, const IntervalParts& parts) {
    out.unknowns.push_back(u);
    out.values.push_back(value);
    out.std_error.push_back(se);
    out.std_error_white.push_back(white);
    out.at_bound.push_back(bound);
    out.interval.push_back(parts);
  };
  const auto from_chain = [&](std::size_t i) {
    take(fit.unknowns[i], fit.values[i], fit.std_error[i], fit.std_error_white[i], fit.at_bound[i],
         i < fit.interval.size() ? fit.interval[i] : IntervalParts{});
  };
  const auto from_friction = [&](std::size_t i) {
    take(friction.unknowns[i], friction.values[i], friction.std_error[i],
         friction.std_error_white[i], friction.at_bound[i], friction.interval[i]);
  };
  std::vector<bool> used(nu, false), used_friction(friction.unknowns.size(), false);
  for (const CalibrationUnknown& u : PistonUnknowns(base)) {
    const std::size_t i = IndexOfUnknown(fit.unknowns, u.name);
    const std::size_t j = IndexOfUnknown(friction.unknowns, u.name);
    if (i < nu) {
      from_chain(i);
      used[i] = true;
    } else if (j < friction.unknowns.size()) {
      from_friction(j);
      used_friction[j] = true;
    }
  }
  for (std::size_t i = 0; i < nu; ++i) {
    if (!used[i]) from_chain(i);
  }
  for (std::size_t j = 0; j < friction.unknowns.size(); ++j) {
    if (!used_friction[j]) from_friction(j);
  }
  out.interval.push_back(delay);
  out.correlation.clear();  // the chain's, of its own unknowns alone
  out.static_n = friction.static_n;
  out.static_interval = friction.static_interval;
  out.static_std_error_n = friction.static_interval.sandwich;
  NoteFrictionSource(&out, friction, source);
  return out;
}

// two independent estimates' sum's interval parts: each part in quadrature
IntervalParts SumOfIndependent(const IntervalParts& a, const IntervalParts& b) {
  IntervalParts s;
  s.sandwich = std::hypot(a.sandwich, b.sandwich);
  s.jackknife = std::hypot(a.jackknife, b.jackknife);
  s.robust = std::hypot(a.robust, b.robust);
  s.mismatch = std::hypot(a.mismatch, b.mismatch);
  s.minima = std::hypot(a.minima, b.minima);
  s.held = std::hypot(a.held, b.held);
  s.total = std::hypot(a.total, b.total);
  s.mismatch_dominates = s.mismatch > s.robust;
  return s;
}

// the chain's fit of the valve and the breakaway with the rest of the friction held at
// the force balance's (identify/friction_shape; `profile` where the caller has it) where
// it pins C_f and the profile has a dry friction; else the chain's fit of all six, its
// source saying why
PistonFit FitWithForceBalance(const LogSignals& log, const pneumatics::ActuatorParams& base,
                              double mass_kg, const PistonFitOptions& options,
                              const FrictionShapeProfile* profile) {
  const bool viscous = base.friction.model == pneumatics::FrictionModel::kViscous;
  FrictionShapeProfile computed;
  if (!viscous && profile == nullptr) {
    computed = ProfileFrictionShape(log, mass_kg, base.cylinder.area_m2,
                                    FrictionShapeOptionsOf(base));
    profile = &computed;
  }
  if (viscous || !profile->computed || !profile->viscous_pinned) {
    PistonFit chain = FitChain(log, base, mass_kg, options, PistonUnknowns(base));
    chain.friction_from = viscous ? kFrictionChainViscous : kFrictionChainNotPinned;
    return chain;
  }
  const FrictionFit friction = ForceBalanceFriction(*profile, base);
  std::vector<CalibrationUnknown> kept;
  for (CalibrationUnknown& u : PistonUnknowns(friction.params)) {
    if (u.name != "coulomb_n" && u.name != "viscous_n_s_per_m") kept.push_back(std::move(u));
  }
  PistonFit out = WithFriction(FitChain(log, friction.params, mass_kg, options, std::move(kept)),
                               friction, base, kFrictionForceBalance);
  // F_s: the force balance's F_c and the chain's excess
  const std::size_t coulomb = IndexOfUnknown(out.unknowns, "coulomb_n");
  const std::size_t excess = IndexOfUnknown(out.unknowns, "static_excess_n");
  if (coulomb < out.unknowns.size() && excess < out.unknowns.size()) {
    out.static_n = out.values[coulomb] + out.values[excess];
    out.static_interval = SumOfIndependent(out.interval[coulomb], out.interval[excess]);
    out.static_std_error_n = out.static_interval.sandwich;
  }
  return out;
}

}  // namespace

PistonFit FitPistonModel(const LogSignals& log, const pneumatics::ActuatorParams& base,
                         double mass_kg, const PistonFitOptions& options,
                         const FrictionShapeProfile* profile) {
  using Source = PistonFitOptions::FrictionSource;
  if (options.friction_from == Source::kForceBalance) {
    return FitWithForceBalance(log, base, mass_kg, options, profile);
  }
  if (options.friction_from == Source::kChain || options.friction_from == Source::kAuto) {
    PistonFit chain = FitChain(log, base, mass_kg, options, PistonUnknowns(base));
    if (options.friction_from == Source::kChain || !chain.cost_mismatch) return chain;
  }
  FrictionFitOptions mechanical;
  mechanical.validation_fraction = options.validation_fraction;
  mechanical.segment_s = options.segment_s;
  mechanical.steps_per_period = options.steps_per_period;
  mechanical.threads = options.threads;
  const FrictionFit friction = FitFrictionFromPressures(log, base, mass_kg, mechanical);
  pneumatics::ActuatorParams held = base;
  held.friction = friction.params.friction;
  if (options.friction_from == Source::kPressuresStart) {
    PistonFit fit = FitChain(log, held, mass_kg, options, PistonUnknowns(held));
    NoteFrictionSource(&fit, friction, "pressures-start");
    return fit;
  }
  std::vector<CalibrationUnknown> valve;
  for (CalibrationUnknown& u : PistonUnknowns(held)) {
    if (u.name == "flow_gain_scale" || u.name == "dead_zone_positive_fraction" ||
        u.name == "dead_zone_negative_fraction") {
      valve.push_back(std::move(u));
    }
  }
  PistonFit out =
      WithFriction(FitChain(log, held, mass_kg, options, std::move(valve)), friction, base,
                   "pressures");
  if (options.friction_from == Source::kAuto) out.friction_from = "pressures (auto)";
  return out;
}

}  // namespace pneumarm::identify
