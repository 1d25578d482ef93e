#include "pneumarm/identify/friction_shape.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace pneumarm::identify {
namespace {

// the chi-square distribution's 95 % quantile at two degrees of freedom (the shape's
// exponent and Stribeck velocity) [-]
constexpr double kChiSquare95TwoDof = 5.991465;
// fewer sliding rows than this and the profile is not computed [-]
constexpr std::size_t kMinSlidingRows = 200;
// exp(-x) below this share of the Stribeck excess counts as zero (x > 40) [-]
constexpr double kNegligibleExponent = 40.0;
// the normal distribution's two-sided 95 % quantile [-]
constexpr double kNormal95 = 1.959964;
// the best shape's Stribeck excess is seen by the sliding rows beyond this many of its
// standard errors (a one-sided test at about 2.3 %) [-]
constexpr double kSeenExcess = 2.0;

// one sliding row: its speed's sign, |y'| and the friction it shows
struct SlidingRow {
  double sign = 0.0;
  double speed_m_per_s = 0.0;
  double log_speed = 0.0;   // log(|y'| / 1 m/s)
  double friction_n = 0.0;  // A (p1 - p2) - m_E y'' [N]
  double t_s = 0.0;         // its time [s]
  std::size_t piece = 0;    // the log's piece it lies in
};

// the local quadratics of the rows whose window lies within one piece of the log, kept
// where the piston slides and has travelled options.min_travel_m since it last reversed
std::vector<SlidingRow> SlidingRows(const LogSignals& log, double mass_kg, double area_m2,
                                    const FrictionShapeOptions& o) {
  const int half = o.window_rows / 2;
  std::vector<SlidingRow> rows;
  std::vector<std::size_t> starts = log.piece_starts;
  if (starts.empty()) starts.push_back(0);
  for (std::size_t piece = 0; piece < starts.size(); ++piece) {
    const std::size_t begin = starts[piece];
    const std::size_t end = piece + 1 < starts.size() ? starts[piece + 1] : log.t_s.size();
    double last_sign = 0.0;     // the sign of y' at the previous row
    double reversal_y_m = 0.0;  // the smoothed position where y' last changed sign
    bool reversed = false;      // a reversal seen in this piece (else the travel is unknown)
    for (std::size_t k = begin + half; k + half < end; ++k) {
      // t - t_k over the window's half-length, so the normal matrix stays well scaled
      const double scale_s = log.t_s[k + half] - log.t_s[k];
      if (!(scale_s > 0.0)) continue;
      Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
      Eigen::Matrix<double, 3, 2> rhs = Eigen::Matrix<double, 3, 2>::Zero();
      for (std::size_t i = k - half; i <= k + half; ++i) {
        const double tau = (log.t_s[i] - log.t_s[k]) / scale_s;
        const Eigen::Vector3d x(1.0, tau, tau * tau);
        normal += x * x.transpose();
        rhs.col(0) += x * log.y_m[i];
        rhs.col(1) += x * (area_m2 * (log.p1_pa[i] - log.p2_pa[i]));
      }
      const Eigen::Matrix<double, 3, 2> c = normal.ldlt().solve(rhs);
      const double y = c(0, 0);
      const double v = c(1, 0) / scale_s;
      const double a = 2.0 * c(2, 0) / (scale_s * scale_s);
      const double sign = v > 0.0 ? 1.0 : -1.0;
      if (sign != last_sign) {
        if (last_sign != 0.0) reversed = true;
        reversal_y_m = y;
        last_sign = sign;
      }
      if (!(std::abs(v) >= o.min_speed_m_per_s)) continue;
      if (!reversed || std::abs(y - reversal_y_m) < o.min_travel_m) continue;
      SlidingRow r;
      r.sign = sign;
      r.speed_m_per_s = std::abs(v);
      r.log_speed = std::log(r.speed_m_per_s);
      r.friction_n = c(0, 1) - mass_kg * a;
      r.t_s = log.t_s[k];
      r.piece = piece;
      rows.push_back(r);
    }
  }
  return rows;
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const std::size_t i = std::min(values.size() - 1, static_cast<std::size_t>(q * values.size()));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(i), values.end());
  return values[i];
}

// the fit at one exponent and Stribeck velocity: the coefficients (non-negative) and the
// cost (sum of squared residuals) [N2]; feasible when the normal equations were solved
struct ShapeFit {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();  // X'X of the columns (s, s e, v)
  double cost = std::numeric_limits<double>::infinity();
  bool feasible = false;
};

// the sums of the shape-independent columns (sign, v) over the rows
struct FixedSums {
  double n = 0.0, speed = 0.0, speed2 = 0.0;  // sum s s, s v, v v
  double sign_f = 0.0, v_f = 0.0, f2 = 0.0;   // sum s F, v F, F F
};

// the least squares of the rows in the form of their normal equations, N = R'R: the
// residuals R c - R^-T X'F, whose squares sum to the rows' sum of squares less a
// constant; Ceres keeps c >= 0
struct NormalResidual {
  Eigen::Matrix3d r;
  Eigen::Vector3d d;
  template <typename T>
  bool operator()(const T* c, T* residual) const {
    for (int i = 0; i < 3; ++i) {
      residual[i] = T(-d(i));
      for (int j = 0; j < 3; ++j) residual[i] += T(r(i, j)) * c[j];
    }
    return true;
  }
};

// the non-negative least-squares coefficients of the normal equations (normal, rhs):
// the unconstrained solution where it is non-negative, else Ceres's with bounds at 0
bool NonNegativeSolve(const Eigen::Matrix3d& normal, const Eigen::Vector3d& rhs,
                      Eigen::Vector3d* c) {
  const Eigen::LLT<Eigen::Matrix3d> llt = normal.llt();
  if (llt.info() != Eigen::Success) return false;
  *c = llt.solve(rhs);
  if (!c->allFinite()) return false;
  if ((c->array() >= 0.0).all()) return true;
  NormalResidual f;
  f.r = llt.matrixU();
  f.d = f.r.transpose().triangularView<Eigen::Lower>().solve(rhs);
  double x[3] = {std::max((*c)(0), 0.0), std::max((*c)(1), 0.0), std::max((*c)(2), 0.0)};
  ceres::Problem problem;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<NormalResidual, 3, 3>(new NormalResidual(f)), nullptr, x);
  for (int i = 0; i < 3; ++i) problem.SetParameterLowerBound(x, i, 0.0);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.max_num_iterations = 100;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) return false;
  *c = Eigen::Vector3d(x[0], x[1], x[2]);
  return true;
}

// row r's regressors at a shape, the row multiplied by its speed's sign: (1, e, |v|) with
// e = exp(-|v / v_s|^delta), so that s F = F_c + (F_s - F_c) e + C_f |v|
Eigen::Vector3d Regressors(const SlidingRow& r, double exponent, double log_stribeck) {
  const double x = std::exp(exponent * (r.log_speed - log_stribeck));
  return Eigen::Vector3d(1.0, x > kNegligibleExponent ? 0.0 : std::exp(-x), r.speed_m_per_s);
}

// the coefficients' cluster-robust covariance at a shape: the rows in blocks of
// block_s within each piece, N^-1 (sum over blocks of g g') N^-1 with g the block's
// sum of x (s F - x'c), times B / (B - 1) for B blocks (at least 2 asked)
Eigen::Matrix3d BlockCovariance(const std::vector<SlidingRow>& rows, const Eigen::Vector3d& c,
                                const Eigen::Matrix3d& normal, double exponent,
                                double log_stribeck, double block_s) {
  Eigen::Matrix3d meat = Eigen::Matrix3d::Zero();
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  std::size_t blocks = 0;
  std::size_t piece = 0;
  double block_start_s = 0.0;
  bool open = false;
  for (const SlidingRow& r : rows) {
    if (!open || r.piece != piece || r.t_s - block_start_s >= block_s) {
      if (open) meat += g * g.transpose();
      g.setZero();
      piece = r.piece;
      block_start_s = r.t_s;
      open = true;
      ++blocks;
    }
    const Eigen::Vector3d x = Regressors(r, exponent, log_stribeck);
    g += x * (r.sign * r.friction_n - x.dot(c));
  }
  if (open) meat += g * g.transpose();
  if (blocks < 2) return Eigen::Matrix3d::Constant(std::numeric_limits<double>::infinity());
  const Eigen::Matrix3d inverse = normal.inverse();
  return static_cast<double>(blocks) / (blocks - 1.0) * inverse * meat * inverse;
}

ShapeFit FitShape(const std::vector<SlidingRow>& rows, const FixedSums& fixed, double exponent,
                  double log_stribeck) {
  double e1 = 0.0, e2 = 0.0, ev = 0.0, ef = 0.0;  // sum e, e e, e |v|, s e F
  for (const SlidingRow& r : rows) {
    const double e = Regressors(r, exponent, log_stribeck)(1);
    if (e == 0.0) continue;
    e1 += e;
    e2 += e * e;
    ev += e * r.speed_m_per_s;
    ef += r.sign * e * r.friction_n;
  }
  Eigen::Matrix3d normal;
  normal << fixed.n, e1, fixed.speed, e1, e2, ev, fixed.speed, ev, fixed.speed2;
  const Eigen::Vector3d rhs(fixed.sign_f, ef, fixed.v_f);
  ShapeFit out;
  out.normal = normal;
  if (!(e2 > 0.0) || !NonNegativeSolve(normal, rhs, &out.c)) return out;
  // sum (F - X c)^2 = sum F^2 - 2 c' X'F + c' N c
  out.cost = std::max(fixed.f2 - 2.0 * out.c.dot(rhs) + out.c.dot(normal * out.c), 0.0);
  out.feasible = true;
  return out;
}

}  // namespace

FrictionShapeOptions FrictionShapeOptionsOf(const pneumatics::ActuatorParams& base) {
  FrictionShapeOptions o;
  o.own_exponent = base.friction.stribeck_exponent;
  o.own_stribeck_velocity_m_per_s = base.friction.stribeck_velocity_m_per_s;
  return o;
}

FrictionShapeProfile ProfileFrictionShape(const LogSignals& log, double mass_kg, double area_m2,
                                          const FrictionShapeOptions& o) {
  FrictionShapeProfile out;
  if (log.p1_pa.size() != log.t_s.size() || log.p2_pa.size() != log.t_s.size()) {
    out.reason = "the log has no chamber pressures (p1, p2)";
    return out;
  }
  if (o.window_rows < 5 || o.window_rows % 2 == 0 || o.exponents.empty() ||
      o.stribeck_velocity_points < 2 ||
      !(o.min_stribeck_velocity_m_per_s > 0.0 &&
        o.max_stribeck_velocity_m_per_s > o.min_stribeck_velocity_m_per_s)) {
    out.reason =
        "the profile's options are not usable (an odd window of at least 5 rows, "
        "one exponent, two Stribeck velocities in increasing order)";
    return out;
  }
  const std::vector<SlidingRow> rows = SlidingRows(log, mass_kg, area_m2, o);
  out.rows = rows.size();
  if (rows.size() < kMinSlidingRows) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "%zu rows slide faster than %.3g m/s, %.3g mm past a reversal (at least %zu "
                  "needed)",
                  rows.size(), o.min_speed_m_per_s, 1e3 * o.min_travel_m, kMinSlidingRows);
    out.reason = buf;
    return out;
  }
  FixedSums fixed;
  std::vector<double> speeds;
  speeds.reserve(rows.size());
  for (const SlidingRow& r : rows) {
    fixed.n += 1.0;
    fixed.speed += r.speed_m_per_s;
    fixed.speed2 += r.speed_m_per_s * r.speed_m_per_s;
    fixed.sign_f += r.sign * r.friction_n;
    fixed.v_f += r.sign * r.speed_m_per_s * r.friction_n;
    fixed.f2 += r.friction_n * r.friction_n;
    speeds.push_back(r.speed_m_per_s);
  }
  out.speed_p50_m_per_s = Quantile(speeds, 0.5);
  out.speed_p99_m_per_s = Quantile(speeds, 0.99);

  const double log_lo = std::log(o.min_stribeck_velocity_m_per_s);
  const double log_hi = std::log(o.max_stribeck_velocity_m_per_s);
  // every feasible (exponent, Stribeck velocity) of the grid, and each exponent's best
  struct GridPoint {
    std::size_t shape = 0;
    ShapeFit fit;
  };
  std::vector<GridPoint> grid;
  std::vector<double> costs;
  struct BestFit {
    ShapeFit fit;
    double log_stribeck = 0.0;
  };
  std::vector<BestFit> best_fits(o.exponents.size());
  for (std::size_t i = 0; i < o.exponents.size(); ++i) {
    FrictionShapeEntry entry;
    entry.exponent = o.exponents[i];
    double best_cost = std::numeric_limits<double>::infinity();
    for (int j = 0; j < o.stribeck_velocity_points; ++j) {
      const double log_vs = log_lo + (log_hi - log_lo) * j / (o.stribeck_velocity_points - 1);
      const ShapeFit fit = FitShape(rows, fixed, entry.exponent, log_vs);
      if (!fit.feasible) continue;
      grid.push_back({i, fit});
      if (!(fit.cost < best_cost)) continue;
      best_cost = fit.cost;
      best_fits[i] = {fit, log_vs};
      entry.feasible = true;
      entry.stribeck_velocity_m_per_s = std::exp(log_vs);
      entry.coulomb_n = fit.c(0);
      entry.static_excess_n = fit.c(1);
      entry.viscous_n_s_per_m = fit.c(2);
    }
    costs.push_back(best_cost);
    out.shapes.push_back(entry);
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < costs.size(); ++i) {
    if (costs[i] < costs[best]) best = i;
  }
  if (!out.shapes[best].feasible) {
    out.shapes.clear();
    out.reason = "the normal equations of no Stribeck shape could be solved";
    return out;
  }
  out.best = best;
  out.correlation_rows = o.correlation_rows > 0.0 ? o.correlation_rows : o.window_rows;
  const double variance = costs[best] / std::max(1.0, fixed.n - 4.0);
  out.residual_n = std::sqrt(variance);
  out.threshold = kChiSquare95TwoDof;
  const auto increase = [&](double cost) {
    return (cost - costs[best]) / (variance * out.correlation_rows);
  };
  // the best shape's coefficients' covariance, cluster-robust over blocks of the log
  {
    const BestFit& b = best_fits[best];
    const Eigen::Matrix3d covariance = BlockCovariance(
        rows, b.fit.c, b.fit.normal, o.exponents[best], b.log_stribeck, o.block_s);
    const auto se = [&](int i) {
      return covariance(i, i) > 0.0 ? std::sqrt(covariance(i, i)) : 0.0;
    };
    out.coulomb_std_error_n = se(0);
    out.static_excess_std_error_n = se(1);
    out.viscous_std_error_n_s_per_m = se(2);
  }
  for (std::size_t i = 0; i < out.shapes.size(); ++i) {
    FrictionShapeEntry& e = out.shapes[i];
    if (!e.feasible) continue;
    e.cost_increase = increase(costs[i]);
    e.admissible = e.cost_increase <= out.threshold;
  }
  // the profile's own curve, where given: fitted at its shape and tested as the grid's
  if (o.own_exponent > 0.0 && o.own_stribeck_velocity_m_per_s > 0.0) {
    const ShapeFit fit =
        FitShape(rows, fixed, o.own_exponent, std::log(o.own_stribeck_velocity_m_per_s));
    FrictionShapeEntry& e = out.own_shape;
    e.exponent = o.own_exponent;
    e.stribeck_velocity_m_per_s = o.own_stribeck_velocity_m_per_s;
    e.feasible = fit.feasible;
    if (fit.feasible) {
      e.coulomb_n = fit.c(0);
      e.static_excess_n = fit.c(1);
      e.viscous_n_s_per_m = fit.c(2);
      e.cost_increase = increase(fit.cost);
      e.admissible = e.cost_increase <= out.threshold;
    }
  }
  // the spread over every grid point the log cannot tell from the best
  out.viscous_low_n_s_per_m = out.coulomb_low_n = std::numeric_limits<double>::infinity();
  out.viscous_high_n_s_per_m = out.coulomb_high_n = -std::numeric_limits<double>::infinity();
  for (const GridPoint& g : grid) {
    if (increase(g.fit.cost) > out.threshold) continue;
    out.viscous_low_n_s_per_m = std::min(out.viscous_low_n_s_per_m, g.fit.c(2));
    out.viscous_high_n_s_per_m = std::max(out.viscous_high_n_s_per_m, g.fit.c(2));
    out.coulomb_low_n = std::min(out.coulomb_low_n, g.fit.c(0));
    out.coulomb_high_n = std::max(out.coulomb_high_n, g.fit.c(0));
  }
  const double mid = 0.5 * (out.viscous_low_n_s_per_m + out.viscous_high_n_s_per_m);
  out.viscous_pinned =
      mid > 0.0 && out.viscous_high_n_s_per_m - out.viscous_low_n_s_per_m <= o.pinned_spread * mid;
  out.computed = true;
  return out;
}

FrictionFit ForceBalanceFriction(const FrictionShapeProfile& p,
                                 const pneumatics::ActuatorParams& base) {
  FrictionFit out;
  out.params = base;
  if (!p.computed || p.best >= p.shapes.size()) return out;
  const FrictionShapeEntry& best = p.shapes[p.best];
  const auto add = [&out](const CalibrationUnknown& u, double value, double std_error, double low,
                          double high) {
    const bool at_bound = value <= u.lower;
    value = std::max(value, u.lower);
    IntervalParts parts;
    parts.sandwich = parts.robust = std_error;
    // the interval holds the shapes' spread: 1.96 x this reaches its farther end
    parts.mismatch = std::max({value - low, high - value, 0.0}) / kNormal95;
    parts.splits.push_back({"stribeck_shapes", high - low, 0.0, parts.mismatch});
    parts.total = std::hypot(parts.robust, parts.mismatch);
    parts.mismatch_dominates = parts.mismatch > parts.robust;
    out.unknowns.push_back(u);
    out.values.push_back(value);
    out.std_error.push_back(std_error);
    out.std_error_white.push_back(std_error);
    out.at_bound.push_back(at_bound);
    out.interval.push_back(parts);
    return value;
  };
  pneumatics::FrictionParams& f = out.params.friction;
  // the profile's own curve where the log does not tell it from the best: then its
  // F_c and C_f, its curve and the base's excess (the force balance does not see the
  // breakaway) are held, and the profile's assumption stands
  const bool own = p.own_shape.admissible &&
                   p.own_shape.exponent == base.friction.stribeck_exponent &&
                   p.own_shape.stribeck_velocity_m_per_s == base.friction.stribeck_velocity_m_per_s;
  const FrictionShapeEntry& held = own ? p.own_shape : best;
  for (const CalibrationUnknown& u : PistonUnknowns(base)) {
    if (u.name == "coulomb_n") {
      f.coulomb_n =
          add(u, held.coulomb_n, p.coulomb_std_error_n, p.coulomb_low_n, p.coulomb_high_n);
    } else if (u.name == "viscous_n_s_per_m") {
      f.viscous_n_s_per_m = add(u, held.viscous_n_s_per_m, p.viscous_std_error_n_s_per_m,
                                p.viscous_low_n_s_per_m, p.viscous_high_n_s_per_m);
    }
  }
  // the curve where the sliding rows see it: its excess beyond kSeenExcess standard
  // errors; else the base's curve and excess (the best shape then has none, and its
  // velocity and exponent say nothing of the speeds below the rows, where the breakaway's
  // curve lies: on reference rig 0 v_s 2 mm/s with the exponent 3, against the rig's
  // 5.6 mm/s, and the chain drove the excess to its bound of 300 N)
  if (!own && best.static_excess_n > kSeenExcess * p.static_excess_std_error_n) {
    f.static_n = f.coulomb_n + best.static_excess_n;
    f.stribeck_velocity_m_per_s = best.stribeck_velocity_m_per_s;
    f.stribeck_exponent = best.exponent;
    out.stribeck_curve = "the force balance's best shape";
  } else {
    f.static_n = f.coulomb_n + std::max(base.friction.static_n - base.friction.coulomb_n, 0.0);
    out.stribeck_curve = own ? "the profile's, admissible to the force balance"
                             : "the profile's (the sliding rows see no Stribeck excess)";
  }
  out.static_n = f.static_n;
  out.converged = true;
  return out;
}

std::string FrictionShapeAdvice(const FrictionShapeProfile& p) {
  if (!p.computed || p.viscous_pinned) return {};
  const FrictionShapeEntry& best = p.shapes[p.best];
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "the log does not pin C_f: its piston slides at %.0f mm/s (99th percentile), "
                "%.1f x the Stribeck velocity of the best shape (%.0f mm/s), and Stribeck "
                "shapes it cannot tell apart give C_f %.0f..%.0f N s/m; a log with steady "
                "sliding to several times the Stribeck velocity pins it (a PRBS of 100 ms "
                "bits, docs/identify.md)",
                1e3 * p.speed_p99_m_per_s, p.speed_p99_m_per_s / best.stribeck_velocity_m_per_s,
                1e3 * best.stribeck_velocity_m_per_s, p.viscous_low_n_s_per_m,
                p.viscous_high_n_s_per_m);
  return buf;
}

}  // namespace pneumarm::identify
