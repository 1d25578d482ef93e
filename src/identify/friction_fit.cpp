#include "pneumarm/identify/friction_fit.hpp"

#include <ceres/ceres.h>
#include <gsl/gsl_cdf.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <utility>

#include "pneumarm/identify/fit_uncertainty.hpp"
#include "pneumarm/identify/linear_fit.hpp"
#include "pneumarm/input_error.hpp"

#include "striped_loop.hpp"

namespace pneumarm::identify {
namespace {

// Ceres works on the unknowns over these (F_c [N], F_s - F_c [N], C_f [N s/m], v_s
// [m/s]), on the bristle stiffness by its decimal logarithm over 1e6 N/m (it spans
// decades: 1e6 N/m is 40 um of presliding at 40 N, a set-valued stiction is stiffer
// still), and on each segment's start velocity over kVelocityScale [m/s]
constexpr const char* kStiffness = "bristle_stiffness_n_per_m";
constexpr double kStiffnessReference = 1e6;  // [N/m]
double ScaleOf(const CalibrationUnknown& u) {
  if (u.name == "coulomb_n") return 25.0;
  if (u.name == "static_excess_n") return 15.0;
  if (u.name == "viscous_n_s_per_m") return 266.55;
  if (u.name == "stribeck_velocity_m_per_s") return 0.02;
  return 1.0;
}
// an unknown's value at Ceres's parameter [its unit], the parameter at a value, and the
// value's derivative by the parameter
double ValueOf(const CalibrationUnknown& u, double theta) {
  return u.name == kStiffness ? kStiffnessReference * std::pow(10.0, theta) : theta * ScaleOf(u);
}
double ThetaOf(const CalibrationUnknown& u, double value) {
  return u.name == kStiffness ? std::log10(value / kStiffnessReference) : value / ScaleOf(u);
}
double SlopeOf(const CalibrationUnknown& u, double theta) {
  return u.name == kStiffness ? std::log(10.0) * ValueOf(u, theta) : ScaleOf(u);
}
constexpr double kVelocityScale = 0.01;

// the sums of the intervals' parts: the split's contrast by Eigen's dot products, the
// robust and mismatch parts by std::hypot (IntervalSums; as the fit's intervals were
// first written, to the bit)
constexpr IntervalSums kFrictionSums{false, true};

pneumatics::ActuatorParams Applied(const pneumatics::ActuatorParams& base,
                                   const std::vector<CalibrationUnknown>& unknowns,
                                   const double* theta) {
  std::vector<double> values(unknowns.size());
  for (std::size_t i = 0; i < unknowns.size(); ++i) {
    values[i] = std::clamp(ValueOf(unknowns[i], theta[i]), unknowns[i].lower, unknowns[i].upper);
  }
  return ApplyUnknowns(base, unknowns, values);
}

// one segment's residuals: the simulated position less the measured, over the
// position sensor's noise; parameters: the unknowns (scaled), the start velocity (scaled)
struct MechanicalSegmentCost {
  const LogSignals* log;
  const pneumatics::ActuatorParams* base;
  const std::vector<CalibrationUnknown>* unknowns;
  double mass_kg;
  std::size_t begin;
  std::size_t end;
  int steps_per_period;
  double y_scale_m;

  bool operator()(double const* const* parameters, double* residuals) const {
    const pneumatics::ActuatorParams p = Applied(*base, *unknowns, parameters[0]);
    const std::size_t n = end - begin;
    std::vector<double> y(n);
    SimulatePistonFromPressures(p, mass_kg, *log, begin, end, steps_per_period,
                                parameters[1][0] * kVelocityScale, y.data());
    for (std::size_t k = 0; k < n; ++k) {
      residuals[k] = (y[k] - log->y_m[begin + k]) / y_scale_m;
      if (!std::isfinite(residuals[k])) return false;
    }
    return true;
  }
};

// the fit of `unknowns` from `base`'s values; the intervals at its optimum
FrictionFit FitUnknowns(const LogSignals& log, const pneumatics::ActuatorParams& base,
                        double mass_kg, const FrictionFitOptions& options,
                        std::vector<CalibrationUnknown> unknowns) {
  const std::string where = log.file.string() + ": ";
  const std::size_t n = log.t_s.size();
  const std::size_t length =
      std::max<std::size_t>(10, std::llround(options.segment_s / log.period_s));
  const auto fitted_rows =
      static_cast<std::size_t>((1.0 - options.validation_fraction) * static_cast<double>(n));
  const auto segments = Segments(log, 0, fitted_rows, length);
  if (segments.size() < 2) {
    throw InputError(where + "too short for the friction's fit: " + std::to_string(segments.size()) +
                     " segments of " + std::to_string(options.segment_s) +
                     " s in the fitted rows, it needs at least 2");
  }
  FrictionFit fit;
  fit.unknowns = std::move(unknowns);
  const int nu = static_cast<int>(fit.unknowns.size());
  const std::size_t g = segments.size();
  fit.segments = g;
  const double y_noise = NoiseStd(log.y_m);
  const double y_scale = std::max(y_noise, 1e-6);
  std::vector<double> theta(nu), scale(nu);
  for (int i = 0; i < nu; ++i) theta[i] = ThetaOf(fit.unknowns[i], fit.unknowns[i].start);
  std::vector<std::array<double, 1>> v0(g);
  for (std::size_t s = 0; s < g; ++s) v0[s][0] = VelocityAt(log, segments[s].first) / kVelocityScale;

  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (std::size_t s = 0; s < g; ++s) {
    auto cost =
        std::make_unique<ceres::DynamicNumericDiffCostFunction<MechanicalSegmentCost, ceres::CENTRAL>>(
            new MechanicalSegmentCost{&log, &base, &fit.unknowns, mass_kg, segments[s].first,
                                      segments[s].second, options.steps_per_period, y_scale});
    cost->AddParameterBlock(nu);
    cost->AddParameterBlock(1);
    cost->SetNumResiduals(static_cast<int>(segments[s].second - segments[s].first));
    problem.AddResidualBlock(cost.get(), nullptr, {theta.data(), v0[s].data()});
    ordering->AddElementToGroup(v0[s].data(), 0);
    costs.push_back(std::move(cost));
  }
  ordering->AddElementToGroup(theta.data(), 1);
  for (int i = 0; i < nu; ++i) {
    problem.SetParameterLowerBound(theta.data(), i, ThetaOf(fit.unknowns[i], fit.unknowns[i].lower));
    problem.SetParameterUpperBound(theta.data(), i, ThetaOf(fit.unknowns[i], fit.unknowns[i].upper));
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_SCHUR;
  solver.linear_solver_ordering = ordering;
  solver.num_threads = 1;  // reproducible sums (as the piston fit)
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-6;
  solver.parameter_tolerance = 1e-8;
  solver.line_search_interpolation_type = ceres::QUADRATIC;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  fit.iterations = static_cast<int>(summary.iterations.size()) - 1;
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  fit.cost = summary.final_cost;
  const double rows = static_cast<double>(problem.NumResiduals());
  fit.noise_floor_cost = 0.5 * rows * (y_noise * y_noise) / (y_scale * y_scale);
  fit.cost_ratio = fit.noise_floor_cost > 0.0 ? fit.cost / fit.noise_floor_cost : 0.0;

  fit.values.assign(nu, 0.0);
  fit.at_bound.assign(nu, false);
  std::vector<int> index;
  for (int i = 0; i < nu; ++i) {
    const CalibrationUnknown& u = fit.unknowns[i];
    fit.values[i] = std::clamp(ValueOf(u, theta[i]), u.lower, u.upper);
    scale[i] = SlopeOf(u, theta[i]);
    const double span = u.upper - u.lower;
    fit.at_bound[i] =
        fit.values[i] <= u.lower + 1e-6 * span || fit.values[i] >= u.upper - 1e-6 * span;
    if (!fit.at_bound[i]) index.push_back(i);
  }
  const int q = static_cast<int>(index.size());

  // per segment: the information and score of the free unknowns, the start velocity
  // eliminated, of all rows and of each part of the row splits (slow against fast
  // measured speed, extending against retracting)
  const std::size_t fitted_end = segments.back().second;
  std::vector<double> speed(fitted_end, 0.0), velocity(fitted_end, 0.0);
  for (std::size_t k = 0; k < fitted_end; ++k) {
    const std::size_t a = k > 0 ? k - 1 : k, b = std::min(k + 1, fitted_end - 1);
    velocity[k] = b > a ? (log.y_m[b] - log.y_m[a]) / (log.t_s[b] - log.t_s[a]) : 0.0;
    speed[k] = std::abs(velocity[k]);
  }
  const double median_speed = UpperMedian(speed);
  constexpr int kRowSplits = 2;
  const char* const kRowSplitNames[kRowSplits] = {"slow_vs_fast_rows", "extending_vs_retracting"};
  std::vector<ClusterScore> whole(g);
  std::vector<std::array<std::pair<ClusterScore, ClusterScore>, kRowSplits>> parts(g);
  std::vector<double> ym(fitted_end, 0.0);
  std::vector<char> ok(g, 0);
  const pneumatics::ActuatorParams fitted = Applied(base, fit.unknowns, theta.data());
  const auto jacobians_of = [&](std::size_t s) {
    const int m = costs[s]->num_residuals();
    Eigen::VectorXd r(m);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jt(m, nu), jb(m, 1);
    const double* parameters[] = {theta.data(), v0[s].data()};
    double* jacobians[] = {jt.data(), jb.data()};
    if (!costs[s]->Evaluate(parameters, r.data(), jacobians)) return;
    Eigen::MatrixXd jp(m, q);
    for (int i = 0; i < q; ++i) jp.col(i) = jt.col(index[i]);
    const Eigen::MatrixXd jbd = jb;
    whole[s] = EliminatedScore(jp, jbd, r);
    const std::size_t begin = segments[s].first;
    for (int split = 0; split < kRowSplits; ++split) {
      std::vector<bool> first(m);
      for (int i = 0; i < m; ++i) {
        const std::size_t k = begin + static_cast<std::size_t>(i);
        first[i] = split == 0 ? speed[k] < median_speed : velocity[k] > 0.0;
      }
      parts[s][split] = SplitResiduals(jp, jbd, r, first);
    }
    for (int i = 0; i < m; ++i) ym[begin + i] = log.y_m[begin + i] + r(i) * y_scale;
    ok[s] = 1;
  };
  RunStriped(g, options.threads, jacobians_of);
  std::vector<ClusterScore> used;
  std::vector<DataSplit> splits(kRowSplits);
  std::vector<bool> early;
  for (std::size_t s = 0; s < g; ++s) {
    if (!ok[s]) continue;
    used.push_back(whole[s]);
    for (int k = 0; k < kRowSplits; ++k) {
      splits[k].first.push_back(parts[s][k].first);
      splits[k].second.push_back(parts[s][k].second);
      splits[k].group.push_back(0);
    }
    early.push_back(2 * s < g);
  }
  for (int k = 0; k < kRowSplits; ++k) splits[k].name = kRowSplitNames[k];
  splits.push_back(SplitOfClusters("first_vs_second_half", used, early));
  if (q == 0 || used.size() < 2) splits.clear();
  const FitUncertainty u = EstimateFitUncertainty(used, splits);
  const double dof = rows - static_cast<double>(nu + g);
  const double sigma2 = dof > 0.0 ? 2.0 * fit.cost / dof : 0.0;
  if (q > 0 && used.size() >= 2) {
    fit.t_quantile = gsl_cdf_tdist_Pinv(0.975, static_cast<double>(used.size()) - 1.0);
  }
  // an estimate's parts from a combination `w` of the free unknowns (scaled units): no
  // minima's or held constants' part, the friction fit's own sums (IntervalSums)
  std::vector<int> free(q);
  for (int i = 0; i < q; ++i) free[i] = i;
  const auto parts_of = [&](const Eigen::VectorXd& w) {
    return IntervalPartsOf(w, u, free, MinimaSpread{}, {}, {}, kFrictionSums);
  };
  fit.std_error.assign(nu, 0.0);
  fit.std_error_white.assign(nu, 0.0);
  fit.interval.assign(nu, IntervalParts{});
  Eigen::VectorXd static_w = Eigen::VectorXd::Zero(q);
  for (int i = 0; i < q; ++i) {
    const int j = index[i];
    Eigen::VectorXd w = Eigen::VectorXd::Zero(q);
    w(i) = scale[j];
    fit.interval[j] = parts_of(w);
    fit.std_error[j] = fit.interval[j].sandwich;
    if (u.white.rows() == q) fit.std_error_white[j] = scale[j] * std::sqrt(std::max(sigma2 * u.white(i, i), 0.0));
    if (fit.unknowns[j].name == "coulomb_n" || fit.unknowns[j].name == "static_excess_n") {
      static_w(i) = scale[j];
    }
  }
  for (int i = 0; i < nu; ++i) {
    if (fit.unknowns[i].name == "coulomb_n" || fit.unknowns[i].name == "static_excess_n") {
      fit.static_n += fit.values[i];
    }
  }
  fit.static_interval = parts_of(static_w);
  fit.params = fitted;
  fit.nrmse_y = Nrmse(log.y_m, ym, segments.front().first, fitted_end);
  return fit;
}

}  // namespace

std::vector<CalibrationUnknown> FrictionUnknowns(const pneumatics::ActuatorParams& base) {
  std::vector<CalibrationUnknown> out;
  for (CalibrationUnknown& u : PistonUnknowns(base)) {
    if (u.name == "coulomb_n" || u.name == "static_excess_n" || u.name == "viscous_n_s_per_m") {
      out.push_back(std::move(u));
    }
  }
  out.push_back({kStiffness, "N/m", 1e5, 3e8, base.friction.bristle_stiffness_n_per_m,
                 "the LuGre bristles' stiffness: 1e5 N/m (400 um of presliding at 40 N) to 3e8 "
                 "N/m (0.13 um; the rigid step at 0.45 ms stays stable to 86 kg)"});
  return out;
}

std::vector<CalibrationUnknown> StribeckUnknown(const pneumatics::ActuatorParams& base) {
  return {{"stribeck_velocity_m_per_s", "m/s", 1e-3, 0.2,
           base.friction.stribeck_velocity_m_per_s,
           "the Stribeck curve's velocity: 1 mm/s (a breakaway alone) to 200 mm/s (beyond the "
           "excitation's speeds)"}};
}

void SimulatePistonFromPressures(const pneumatics::ActuatorParams& p, double mass_kg,
                                 const LogSignals& log, std::size_t begin, std::size_t end,
                                 int steps_per_period, double v0_m_per_s, double* y_m) {
  const double stroke = pneumatics::Stroke_m(p.cylinder);
  const int substeps = std::max(p.substeps, 1);
  const bool lugre = p.friction.model == pneumatics::FrictionModel::kLuGre;
  double y = log.y_m[begin];
  double v = v0_m_per_s;
  pneumatics::ActuatorState s = pneumatics::InitialState(p);
  s.pressure_a_pa = log.p1_pa[begin];
  s.pressure_b_pa = log.p2_pa[begin];
  if (lugre) {
    // the bristle at the force balance, as far as the dry friction reaches
    const pneumatics::FrictionParams f = pneumatics::FrictionAt(p, s);
    const double g = pneumatics::StribeckCurve_n(f, v);
    const double drive =
        p.cylinder.area_m2 * (s.pressure_a_pa - s.pressure_b_pa) - f.viscous_n_s_per_m * v;
    s.bristle_m = std::clamp(drive, -g, g) / f.bristle_stiffness_n_per_m;
  }
  double assumed = y;
  for (std::size_t k = begin; k < end; ++k) {
    y_m[k - begin] = y;
    if (k + 1 == end) break;
    const double h = (log.t_s[k + 1] - log.t_s[k]) / static_cast<double>(steps_per_period);
    for (int j = 0; j < steps_per_period; ++j) {
      // the measured pressures at the physics step's start
      const double w = static_cast<double>(j) / static_cast<double>(steps_per_period);
      s.pressure_a_pa = log.p1_pa[k] + w * (log.p1_pa[k + 1] - log.p1_pa[k]);
      s.pressure_b_pa = log.p2_pa[k] + w * (log.p2_pa[k + 1] - log.p2_pa[k]);
      const pneumatics::FrictionParams f = pneumatics::FrictionAt(p, s);
      // the simulator's coupling (pneumatics::StateAtPosition's bristle part)
      if (p.coupling == pneumatics::PistonCoupling::kPosition && y != assumed) {
        s.bristle_m = pneumatics::ShiftBristle(f, s.bristle_m, v, y - assumed);
      }
      const double a = pneumatics::PistonForce_n(p, s, v) / mass_kg;
      // the bristle over the step at its start velocity, in the profile's sub-steps (as
      // pneumatics::Advance steps it)
      for (int i = 0; lugre && i < substeps; ++i) {
        s.bristle_m = pneumatics::AdvanceBristle(f, s.bristle_m, v, h / substeps);
      }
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

FrictionFit FitFrictionFromPressures(const LogSignals& log, const pneumatics::ActuatorParams& base,
                                     double mass_kg, const FrictionFitOptions& options) {
  const std::string where = log.file.string() + ": ";
  if (log.p1_pa.empty() || log.p2_pa.empty()) {
    throw InputError(where +
                     "the log has no columns 'p1' and 'p2': the friction is fitted to the "
                     "position driven by the measured chamber pressures");
  }
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg)) {
    throw InputError(where + "the equivalent mass must be a positive number of kg");
  }
  if (options.steps_per_period < 1) throw InputError(where + "steps per period must be at least 1");
  // the cost has local minima in the friction (from F_c 15 N, F_s 20 N, C_f 400 N s/m
  // the configured plant's 30 s log ended at F_c 36 N, C_f 0 and 27000 x the noise floor,
  // from the profile's at 12 x): the fit from the profile's values and from seeded
  // starts spread about them, the least cost kept
  const std::vector<CalibrationUnknown> unknowns = FrictionUnknowns(base);
  FrictionFit best = FitUnknowns(log, base, mass_kg, options, unknowns);
  std::mt19937_64 rng(options.restart_seed);
  std::uniform_real_distribution<double> spread(-std::log(2.0), std::log(2.0));
  std::uniform_real_distribution<double> decades(-0.5, 1.5);
  for (int r = 0; r < options.restarts; ++r) {
    std::vector<CalibrationUnknown> from = unknowns;
    for (CalibrationUnknown& u : from) {
      const double origin = u.start > 0.0 ? u.start : 0.1 * ScaleOf(u);
      const double value = u.name == kStiffness ? u.start * std::pow(10.0, decades(rng))
                                                : origin * std::exp(spread(rng));
      u.start = std::clamp(value, u.lower, u.upper);
    }
    FrictionFit f = FitUnknowns(log, base, mass_kg, options, from);
    f.iterations += best.iterations;
    if (f.cost < best.cost) {
      f.unknowns = unknowns;  // the profile's starts reported
      best = std::move(f);
    } else {
      best.iterations = f.iterations;
    }
  }
  if (!options.stribeck_candidate) return best;
  // the Stribeck velocity freed with the rest from the best fit
  std::vector<CalibrationUnknown> with = unknowns;
  for (std::size_t i = 0; i < with.size(); ++i) with[i].start = best.values[i];
  const CalibrationUnknown candidate = StribeckUnknown(base).front();
  with.push_back(candidate);
  FrictionFit free = FitUnknowns(log, base, mass_kg, options, with);
  for (std::size_t i = 0; i < unknowns.size(); ++i) free.unknowns[i].start = unknowns[i].start;
  OptionalUnknown d;
  const std::size_t i = with.size() - 1;
  d.name = candidate.name;
  d.unit = candidate.unit;
  d.default_value = candidate.start;
  d.value = free.values[i];
  d.std_error = free.interval[i].total;
  d.ci95_low = d.value - free.t_quantile * d.std_error;
  d.ci95_high = d.value + free.t_quantile * d.std_error;
  d.at_bound = free.at_bound[i];
  d.switched_on = !d.at_bound && d.std_error > 0.0 &&
                  (d.ci95_low > d.default_value || d.ci95_high < d.default_value);
  d.reason = d.at_bound ? "at its bound: not identified by this log"
             : d.switched_on ? "its 95 % interval excludes the profile's value"
                             : "its 95 % interval holds the profile's value: the log does not "
                               "support it";
  free.iterations += best.iterations;
  FrictionFit out = d.switched_on ? std::move(free) : std::move(best);
  if (!d.switched_on) out.iterations = free.iterations;
  out.stribeck = d;
  return out;
}

}  // namespace pneumarm::identify
