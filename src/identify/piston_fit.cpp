#include "pneumarm/identify/piston_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>

#include "pneumarm/input_error.hpp"
#include "pneumarm/identify/linear_fit.hpp"

namespace pneumarm::identify {
namespace {

// Ceres works on the unknowns divided by these, so that all are of order 1 (flow scale,
// dead zones, F_c [N], F_s - F_c [N], C_f [N s/m])
constexpr std::array<double, kPistonUnknowns> kScale = {1.0, 0.05, 0.05, 25.0, 15.0, 266.55};
// and on each segment's start velocity in units of this [m/s], its start pressures'
// corrections to the measured ones in units of this [Pa]
constexpr double kVelocityScale = 0.01;
constexpr double kPressureScale = 1e3;
// the start parameters of a segment: velocity, chamber A and B pressure corrections
constexpr int kStartParameters = 3;
// rows a segment must have to be fitted or scored
constexpr std::size_t kMinSegmentRows = 10;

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

long FloorDiv(long a, long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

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
  std::vector<double> values(kPistonUnknowns);
  for (int i = 0; i < kPistonUnknowns; ++i) {
    values[i] = std::clamp(scaled[i] * kScale[i], unknowns[i].lower, unknowns[i].upper);
  }
  return ApplyUnknowns(base, unknowns, values);
}

// the weighted residuals of one segment: y, p_a, p_b, each over its channel's scale
struct SegmentCost {
  const LogSignals* log;
  const pneumatics::ActuatorParams* base;
  const std::vector<CalibrationUnknown>* unknowns;
  const int* delay_steps;
  double mass_kg;
  std::size_t begin;
  std::size_t end;
  int steps_per_period;
  double y_scale_m;
  double p_scale_pa;

  bool operator()(double const* const* parameters, double* residuals) const {
    const pneumatics::ActuatorParams p = Applied(*base, *unknowns, parameters[0]);
    const std::size_t n = end - begin;
    std::vector<double> y(n), pa(n), pb(n);
    SimulatePistonSegment(p, mass_kg, *log, begin, end, steps_per_period, *delay_steps,
                          parameters[1][0] * kVelocityScale, y.data(), pa.data(), pb.data(),
                          parameters[1][1] * kPressureScale, parameters[1][2] * kPressureScale);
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

// [begin, end) cut into segments of `length` rows; a short tail joins the last one
std::vector<std::pair<std::size_t, std::size_t>> Segments(std::size_t begin, std::size_t end,
                                                          std::size_t length) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t b = begin; b < end; b += length) {
    const std::size_t e = std::min(b + length, end);
    if (e - b < kMinSegmentRows && !out.empty()) {
      out.back().second = e;
    } else if (e - b >= kMinSegmentRows) {
      out.emplace_back(b, e);
    }
  }
  return out;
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

double StdDev(const std::vector<double>& v, std::size_t begin, std::size_t end) {
  double mean = 0.0;
  for (std::size_t k = begin; k < end; ++k) mean += v[k];
  mean /= static_cast<double>(end - begin);
  double var = 0.0;
  for (std::size_t k = begin; k < end; ++k) var += (v[k] - mean) * (v[k] - mean);
  return std::sqrt(var / static_cast<double>(end - begin));
}

// NRMSE of both pressures pooled over [begin, end)
double PressureNrmse(const LogSignals& log, const PistonFit& f, std::size_t begin,
                     std::size_t end) {
  double num = 0.0, den = 0.0;
  for (const auto& [meas, model] :
       {std::pair{&log.p1_pa, &f.predicted_pa_pa}, std::pair{&log.p2_pa, &f.predicted_pb_pa}}) {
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
       "overlap toward P->A, a fraction of the half stroke: 0 (zero-lapped) to 30 %"},
      {"dead_zone_negative_fraction", "-", 0.0, 0.3, base.valve.dead_zone_negative_fraction,
       "overlap toward P->B, as the positive side"},
      {"coulomb_n", "N", 0.5, 300.0, f.coulomb_n,
       "sliding friction of the seals: up to 60 % of A * p_supply (482 N)"},
      {"static_excess_n", "N", 0.0, 300.0, std::max(f.static_n - f.coulomb_n, 0.0),
       "breakaway above sliding friction, F_s - F_c >= 0"},
      {"viscous_n_s_per_m", "N s/m", 0.0, 5000.0, f.viscous_n_s_per_m,
       "viscous friction: up to 19 x Table 1's C_f"},
  };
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

void SimulatePistonSegment(const pneumatics::ActuatorParams& p, double mass_kg,
                           const LogSignals& log, std::size_t begin, std::size_t end,
                           int steps_per_period, int delay_steps, double v0_m_per_s, double* y_m,
                           double* pa_pa, double* pb_pa, double pa_correction_pa,
                           double pb_correction_pa) {
  const long spp = steps_per_period;
  const long last = static_cast<long>(log.u_v.size()) - 1;
  const double limit = p.valve.max_command_v;
  // the command the valve sees during physics step g (counted from the log's start)
  const auto command = [&](long g) {
    const long row = std::clamp(FloorDiv(g - delay_steps, spp), 0L, last);
    return std::clamp(log.u_v[static_cast<std::size_t>(row)], -limit, limit);
  };
  const double h = log.period_s / static_cast<double>(spp);
  const double stroke = pneumatics::Stroke_m(p.cylinder);
  double y = log.y_m[begin];
  double v = v0_m_per_s;
  // the measured state: pressures, the spool at its command, the bristle at the force
  // balance (as far as the dry friction reaches), temperatures at the supply's
  pneumatics::ActuatorState s = pneumatics::InitialState(p);
  s.pressure_a_pa = log.p1_pa[begin] + pa_correction_pa;
  s.pressure_b_pa = log.p2_pa[begin] + pb_correction_pa;
  // the gas at those pressures as the plant's process left it (polytropic: T follows p)
  s.temperature_a_k = pneumatics::ProcessTemperature_k(p.thermo, s.pressure_a_pa);
  s.temperature_b_k = pneumatics::ProcessTemperature_k(p.thermo, s.pressure_b_pa);
  s.spool = pneumatics::SpoolReference(p.valve, command(static_cast<long>(begin) * spp));
  if (p.friction.model == pneumatics::FrictionModel::kLuGre) {
    const double g = pneumatics::StribeckCurve_n(p.friction, v);
    const double drive =
        p.cylinder.area_m2 * (s.pressure_a_pa - s.pressure_b_pa) - p.friction.viscous_n_s_per_m * v;
    s.bristle_m = std::clamp(drive, -g, g) / p.friction.bristle_stiffness_n_per_m;
  }
  for (std::size_t k = begin; k < end; ++k) {
    y_m[k - begin] = y;
    pa_pa[k - begin] = s.pressure_a_pa;
    pb_pa[k - begin] = s.pressure_b_pa;
    if (k + 1 == end) break;
    for (long j = 0; j < spp; ++j) {
      // semi-implicit Euler, as MuJoCo's: the velocity from the force at the step's
      // start, the position with the new velocity; the chambers follow that motion
      const double a = pneumatics::PistonForce_n(p, s, v) / mass_kg;
      double v_next = v + h * a;
      double y_next = y + h * v_next;
      if (y_next <= 0.0 || y_next >= stroke) {
        y_next = std::clamp(y_next, 0.0, stroke);
        v_next = 0.0;
      }
      s = pneumatics::Advance(p, s, command(static_cast<long>(k) * spp + j), y, (y_next - y) / h, h)
              .state;
      y = y_next;
      v = v_next;
    }
  }
}

PistonFit FitPistonModel(const LogSignals& log, const pneumatics::ActuatorParams& base,
                         double mass_kg, const PistonFitOptions& options) {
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
  fit.unknowns = PistonUnknowns(base);
  fit.mass_kg = mass_kg;
  fit.segment_samples =
      std::max<std::size_t>(kMinSegmentRows, std::llround(options.segment_s / log.period_s));
  fit.fit_samples =
      static_cast<std::size_t>((1.0 - options.validation_fraction) * static_cast<double>(n));
  const auto fit_segments = Segments(0, fit.fit_samples, fit.segment_samples);
  const auto validation_segments = Segments(fit.fit_samples, n, fit.segment_samples);
  if (fit_segments.size() < 2 || validation_segments.empty()) {
    throw InputError(where + "too short for the piston model: " + std::to_string(n) +
                     " rows make " + std::to_string(fit_segments.size()) + " fitted segments of " +
                     Format(options.segment_s) + " s and " +
                     std::to_string(validation_segments.size()) +
                     " held out; it needs at least 2 and 1");
  }
  const double y_scale = std::max(StdDev(log.y_m, 0, fit.fit_samples), 1e-4);
  const double p_scale =
      std::max({StdDev(log.p1_pa, 0, fit.fit_samples), StdDev(log.p2_pa, 0, fit.fit_samples), 1e3});

  pneumatics::ActuatorParams start = base;
  if (options.substeps > 0) start.substeps = options.substeps;
  std::array<double, kPistonUnknowns> theta{};
  for (int i = 0; i < kPistonUnknowns; ++i) theta[i] = fit.unknowns[i].start / kScale[i];
  int delay = 0;
  // per segment: start velocity, pressure corrections (scaled)
  std::vector<std::array<double, kStartParameters>> v0(fit_segments.size());
  for (std::size_t s = 0; s < fit_segments.size(); ++s) {
    v0[s] = {VelocityAt(log, fit_segments[s].first) / kVelocityScale, 0.0, 0.0};
  }

  // the cost functions are shared by the full problem and the coarse one, a few
  // segments spread over the fitted part on which the delay is profiled
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  for (std::size_t s = 0; s < fit_segments.size(); ++s) {
    auto cost =
        std::make_unique<ceres::DynamicNumericDiffCostFunction<SegmentCost, ceres::FORWARD>>(
            new SegmentCost{&log, &start, &fit.unknowns, &delay, mass_kg, fit_segments[s].first,
                            fit_segments[s].second, options.steps_per_period, y_scale, p_scale});
    cost->AddParameterBlock(kPistonUnknowns);
    cost->AddParameterBlock(kStartParameters);
    cost->SetNumResiduals(static_cast<int>(3 * (fit_segments[s].second - fit_segments[s].first)));
    costs.push_back(std::move(cost));
  }
  const std::vector<std::size_t> coarse_segments = SpreadSegments(
      fit_segments.size(), static_cast<std::size_t>(std::max(options.coarse_segments, 1)));
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::Problem coarse(problem_options);
  // each segment's start parameters enter its residual block only: they are eliminated
  // first (Schur complement), the unknowns' 6 x 6 system is what is factorised
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  auto coarse_ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (std::size_t s = 0; s < fit_segments.size(); ++s) {
    problem.AddResidualBlock(costs[s].get(), nullptr, theta.data(), v0[s].data());
    ordering->AddElementToGroup(v0[s].data(), 0);
  }
  for (std::size_t s : coarse_segments) {
    coarse.AddResidualBlock(costs[s].get(), nullptr, theta.data(), v0[s].data());
    coarse_ordering->AddElementToGroup(v0[s].data(), 0);
  }
  ordering->AddElementToGroup(theta.data(), 1);
  coarse_ordering->AddElementToGroup(theta.data(), 1);
  for (ceres::Problem* pr : {&problem, &coarse}) {
    for (int i = 0; i < kPistonUnknowns; ++i) {
      pr->SetParameterLowerBound(theta.data(), i, fit.unknowns[i].lower / kScale[i]);
      pr->SetParameterUpperBound(theta.data(), i, fit.unknowns[i].upper / kScale[i]);
    }
  }

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_SCHUR;
  solver.num_threads = options.threads;
  solver.parameter_tolerance = 1e-7;
  // the projected line search that keeps the bounded steps useful interpolates the cost
  // alone: the default (cubic) asks for a gradient, a whole numeric Jacobian, at every
  // trial step
  solver.line_search_interpolation_type = ceres::QUADRATIC;
  ceres::Solver::Summary summary;
  const auto solve = [&](ceres::Problem& pr,
                         const std::shared_ptr<ceres::ParameterBlockOrdering>& o, int iterations,
                         double function_tolerance) {
    solver.linear_solver_ordering = o;
    solver.max_num_iterations = iterations;
    solver.function_tolerance = function_tolerance;
    ceres::Solve(solver, &pr, &summary);
    fit.iterations += static_cast<int>(summary.iterations.size()) - 1;
    return summary.IsSolutionUsable() ? summary.final_cost
                                      : std::numeric_limits<double>::infinity();
  };

  // the loop delay by its profile: at each delay tried, the unknowns and the coarse
  // segments' starts are fitted (from the previous delay's fit) and the delay of least
  // fitted cost is kept. A cost compared at fixed parameters favours the delay they were
  // fitted at, since the gain and the segments' start corrections absorb part of a delay
  // (docs/identify.md). Whole periods first, then halving steps around the best.
  struct Point {
    std::array<double, kPistonUnknowns> theta;
    std::vector<std::array<double, kStartParameters>> starts;
  };
  const auto save = [&] { return Point{theta, v0}; };
  const auto restore = [&](const Point& x) {
    theta = x.theta;
    v0 = x.starts;
  };
  const int spp = options.steps_per_period;
  const int max_steps =
      static_cast<int>(std::floor(options.max_delay_s / log.period_s * spp + 1e-9));
  std::vector<double> profile(static_cast<std::size_t>(max_steps) + 1,
                              std::numeric_limits<double>::quiet_NaN());
  int best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  Point best_point = save();
  const auto profile_at = [&](int d) {
    if (d < 0 || d > max_steps || !std::isnan(profile[static_cast<std::size_t>(d)])) return;
    delay = d;
    ++fit.delays_tried;
    const double c = solve(coarse, coarse_ordering, options.profile_iterations, 1e-6);
    profile[static_cast<std::size_t>(d)] = c;
    if (c < best_cost) {
      best_cost = c;
      best = d;
      best_point = save();
    }
  };
  // whole periods up from 0 until the profile has risen at two periods in a row past
  // its least (one minimum in 0..max_delay_s, which is shorter than the excitation's
  // bits: a longer delay only shifts the response further from the log)
  for (int d = 0, rises = 0; d <= max_steps && rises < 2; d += spp) {
    const double before = d >= spp ? profile[static_cast<std::size_t>(d - spp)] : 0.0;
    profile_at(d);
    rises = d > best && profile[static_cast<std::size_t>(d)] > before ? rises + 1 : 0;
  }
  for (int h = spp / 2; h >= 1; h /= 2) {
    const int centre = best;
    for (int d : {centre - h, centre + h}) {
      restore(best_point);
      profile_at(d);
    }
  }
  fit.delay_profile = profile;

  // the final fit, all segments, at the delay found
  restore(best_point);
  delay = best;
  solve(problem, ordering, options.max_iterations, 1e-7);
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  const int d = best;
  fit.delay_steps = d;
  fit.delay_s = d * log.period_s / spp;
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.num_threads = options.threads;

  // the covariance of the unknowns, scaled by the residual variance
  const double cost = [&] {
    double c = 0.0;
    problem.Evaluate(evaluate, &c, nullptr, nullptr, nullptr);
    return c;
  }();
  const double m = static_cast<double>(problem.NumResiduals());
  const double dof = m - static_cast<double>(problem.NumParameters());
  const double sigma2 = dof > 0.0 ? 2.0 * cost / dof : 0.0;
  fit.residual_std = std::sqrt(sigma2);
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;
  cov_options.null_space_rank = -1;
  cov_options.num_threads = options.threads;
  ceres::Covariance covariance(cov_options);
  std::array<double, kPistonUnknowns * kPistonUnknowns> cov{};
  const std::vector<std::pair<const double*, const double*>> blocks = {
      {theta.data(), theta.data()}};
  const bool have_cov = covariance.Compute(blocks, &problem) &&
                        covariance.GetCovarianceBlock(theta.data(), theta.data(), cov.data());
  for (int i = 0; i < kPistonUnknowns; ++i) {
    const CalibrationUnknown& u = fit.unknowns[i];
    fit.values[i] = std::clamp(theta[i] * kScale[i], u.lower, u.upper);
    const double span = u.upper - u.lower;
    fit.at_bound[i] =
        fit.values[i] <= u.lower + 1e-6 * span || fit.values[i] >= u.upper - 1e-6 * span;
    const double var = cov[i * kPistonUnknowns + i] * kScale[i] * kScale[i] * sigma2;
    fit.std_error[i] = have_cov && var > 0.0 ? std::sqrt(var) : 0.0;
  }
  fit.static_n = fit.values[3] + fit.values[4];
  const double var_fs = (cov[3 * kPistonUnknowns + 3] * kScale[3] * kScale[3] +
                         cov[4 * kPistonUnknowns + 4] * kScale[4] * kScale[4] +
                         2.0 * cov[3 * kPistonUnknowns + 4] * kScale[3] * kScale[4]) *
                        sigma2;
  fit.static_std_error_n = have_cov && var_fs > 0.0 ? std::sqrt(var_fs) : 0.0;
  fit.params = Applied(base, fit.unknowns, theta.data());
  const pneumatics::ActuatorParams simulated = Applied(start, fit.unknowns, theta.data());
  fit.params.loop_delay_s = fit.delay_s;

  // the prediction over the whole log, segment by segment from the measured state
  fit.predicted_y_m.assign(n, 0.0);
  fit.predicted_pa_pa.assign(n, 0.0);
  fit.predicted_pb_pa.assign(n, 0.0);
  std::vector<std::pair<std::size_t, std::size_t>> all = fit_segments;
  all.insert(all.end(), validation_segments.begin(), validation_segments.end());
  for (std::size_t s = 0; s < all.size(); ++s) {
    // the fitted segments from their fitted starts, the held-out ones from the measured
    const bool fitted = s < fit_segments.size();
    const double vs = fitted ? v0[s][0] * kVelocityScale : VelocityAt(log, all[s].first);
    SimulatePistonSegment(
        simulated, mass_kg, log, all[s].first, all[s].second, spp, d, vs,
        fit.predicted_y_m.data() + all[s].first, fit.predicted_pa_pa.data() + all[s].first,
        fit.predicted_pb_pa.data() + all[s].first, fitted ? v0[s][1] * kPressureScale : 0.0,
        fitted ? v0[s][2] * kPressureScale : 0.0);
  }
  const std::size_t fit_end = fit_segments.back().second;
  fit.nrmse_y_fit = Nrmse(log.y_m, fit.predicted_y_m, 0, fit_end);
  fit.nrmse_y_validation = Nrmse(log.y_m, fit.predicted_y_m, fit_end, n);
  fit.nrmse_p_validation = PressureNrmse(log, fit, fit_end, n);
  return fit;
}

}  // namespace pneumarm::identify
