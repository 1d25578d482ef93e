// The friction from the measured pressures on a log of the real simulator (MuJoCo, the
// pneumatic actuator, the sensors' noise and quantisation): the configured plant gives
// its friction back within the intervals from a start away from it, and an independent
// formulation of the same physics (the force balance on the rows where the piston
// slides: A (p1 - p2) - m_E y'' against the steady sliding friction, by linear least
// squares on a smoothed position) agrees with the output-error fit; a log whose chamber
// A sensor reads 2 kPa high (a force of 1.6 N the friction cannot be) is not described.

#include "pneumarm/identify/friction_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <vector>

#include "../support/excitation_log.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::identify {
namespace {

using pneumarm::testing::PrbsExcitation;
using pneumarm::testing::RunLog;

// the shipped PRBS excitation of config/robot.yaml's plant, 20 s (made once)
const LogSignals& ConfiguredLog() {
  static const LogSignals log = RunLog(PrbsExcitation(20.0), "excitation_prbs_134");
  return log;
}

// a start away from the truth: what a user would guess
pneumatics::ActuatorParams PerturbedStart(pneumatics::ActuatorParams p) {
  p.friction.coulomb_n = 15.0;
  p.friction.static_n = 20.0;
  p.friction.viscous_n_s_per_m *= 1.5;
  p.friction.bristle_stiffness_n_per_m = 3e6;
  return p;
}

TEST(FrictionFit, TheConfiguredPlantGivesItsFrictionBackWithinItsIntervals) {
  const pneumatics::ActuatorParams truth = PrbsExcitation(1.0).pneumatics;
  const LogSignals& log = ConfiguredLog();
  const FrictionFit fit = FitFrictionFromPressures(log, PerturbedStart(truth), LogMass_kg(log));
  const double truths[] = {truth.friction.coulomb_n,
                           truth.friction.static_n - truth.friction.coulomb_n,
                           truth.friction.viscous_n_s_per_m,
                           truth.friction.bristle_stiffness_n_per_m};
  ASSERT_EQ(fit.unknowns.size(), 4u);  // the Stribeck velocity not switched on
  for (std::size_t i = 0; i < fit.unknowns.size(); ++i) {
    const double half = fit.t_quantile * fit.interval[i].total;
    std::printf("%s = %.5g +- %.3g (robust %.3g, mismatch %.3g), truth %.5g\n",
                fit.unknowns[i].name.c_str(), fit.values[i], half, fit.interval[i].robust,
                fit.interval[i].mismatch, truths[i]);
    EXPECT_FALSE(fit.at_bound[i]) << fit.unknowns[i].name;
    EXPECT_NEAR(fit.values[i], truths[i], half) << fit.unknowns[i].name;
  }
  std::printf("F_s %.4g N, cost %.3g x the position's noise floor, NRMSE %.4f, %d iterations; "
              "stribeck free %.4g in [%.4g, %.4g] m/s\n",
              fit.static_n, fit.cost_ratio, fit.nrmse_y, fit.iterations, fit.stribeck.value,
              fit.stribeck.ci95_low, fit.stribeck.ci95_high);
  // the breakaway, which the stuck piston's many rows pin
  EXPECT_NEAR(fit.static_n / truth.friction.static_n, 1.0, 0.05);
  EXPECT_FALSE(fit.stribeck.switched_on) << fit.stribeck.reason;
  EXPECT_NEAR(fit.stribeck.value, truth.friction.stribeck_velocity_m_per_s,
              0.5 * (fit.stribeck.ci95_high - fit.stribeck.ci95_low));
  EXPECT_TRUE(fit.converged);
}

// the force balance m_E y'' = A (p1 - p2) - F on the rows where the piston slides faster
// than 10 mm/s, y'' and y' from a local quadratic through 41 rows (72 ms) of the measured
// position, F the steady sliding friction of `friction` at y': the residual force
// against the motion, A (p1 - p2) - m_E y'' - F, its mean over those rows [N]
struct ForceBalance {
  double mean_n = 0.0;
  double std_n = 0.0;
  int rows = 0;
};
ForceBalance ForceBalanceOf(const LogSignals& log, double mass_kg, double area_m2,
                            const pneumatics::FrictionParams& friction) {
  constexpr int kHalf = 20;
  double sum = 0.0, sum2 = 0.0;
  int rows = 0;
  for (std::size_t k = kHalf; k + kHalf < log.t_s.size(); ++k) {
    Eigen::MatrixXd a(2 * kHalf + 1, 3);
    Eigen::VectorXd b(2 * kHalf + 1);
    for (int i = -kHalf; i <= kHalf; ++i) {
      const double t = log.t_s[k + i] - log.t_s[k];
      a.row(i + kHalf) << 1.0, t, t * t;
      b(i + kHalf) = log.y_m[k + i];
    }
    const Eigen::Vector3d c = a.colPivHouseholderQr().solve(b);
    const double v = c(1), acc = 2.0 * c(2);
    if (std::abs(v) < 0.01) continue;
    const double r = (v > 0.0 ? 1.0 : -1.0) *
                     (area_m2 * (log.p1_pa[k] - log.p2_pa[k]) - mass_kg * acc -
                      pneumatics::SteadySlidingFriction_n(friction, v));
    sum += r;
    sum2 += r * r;
    ++rows;
  }
  ForceBalance out;
  out.rows = rows;
  out.mean_n = rows > 0 ? sum / rows : 0.0;
  out.std_n = rows > 0 ? std::sqrt(std::max(sum2 / rows - out.mean_n * out.mean_n, 0.0)) : 0.0;
  return out;
}

TEST(FrictionFit, TheForceBalanceOnTheSlidingRowsAgreesWithTheOutputErrorFit) {
  const pneumatics::ActuatorParams truth = PrbsExcitation(1.0).pneumatics;
  const pneumatics::ActuatorParams start = PerturbedStart(truth);
  const LogSignals& log = ConfiguredLog();
  const double mass = LogMass_kg(log);
  const double area = truth.cylinder.area_m2;
  const FrictionFit fit = FitFrictionFromPressures(log, start, mass);
  const ForceBalance fitted = ForceBalanceOf(log, mass, area, fit.params.friction);
  const ForceBalance at_truth = ForceBalanceOf(log, mass, area, truth.friction);
  const ForceBalance at_start = ForceBalanceOf(log, mass, area, start.friction);
  std::printf("force balance on %d sliding rows, mean (sd) of the residual force: fit %.3g (%.3g) "
              "N, truth %.3g (%.3g) N, start %.3g (%.3g) N\n",
              fitted.rows, fitted.mean_n, fitted.std_n, at_truth.mean_n, at_truth.std_n,
              at_start.mean_n, at_start.std_n);
  ASSERT_GT(fitted.rows, 1000);
  // within 2 N of balance (the truth's LuGre leaves 1.5 N: its bristle's transients, the
  // smoothing), the fit and the truth within 0.5 N of each other, the start 14 N off
  EXPECT_LT(std::abs(fitted.mean_n), 2.0);
  EXPECT_LT(std::abs(fitted.mean_n - at_truth.mean_n), 0.5);
  EXPECT_GT(std::abs(at_start.mean_n), 5.0);
}

TEST(FrictionFit, APressureSensorOffsetIsNotDescribed) {
  const pneumatics::ActuatorParams truth = PrbsExcitation(1.0).pneumatics;
  LogSignals offset = ConfiguredLog();
  for (double& p : offset.p1_pa) p += 2000.0;
  const double mass = LogMass_kg(offset);
  // the three and the stiffness alone, from the truth, 30 iterations at most (the offset
  // log's fit converges slowly: it is not described)
  FrictionFitOptions options;
  options.stribeck_candidate = false;
  options.max_iterations = 30;
  const FrictionFit fit = FitFrictionFromPressures(ConfiguredLog(), truth, mass, options);
  const FrictionFit off = FitFrictionFromPressures(offset, truth, mass, options);
  std::printf("cost over the noise floor %.3g, with chamber A 2 kPa high %.3g\n", fit.cost_ratio,
              off.cost_ratio);
  EXPECT_GT(off.cost_ratio, 3.0 * fit.cost_ratio);
}

TEST(FrictionFit, ABalancedStuckPistonStaysWhereItIs) {
  LogSignals log;
  log.file = "stuck.csv";
  log.period_s = 1.8e-3;
  for (int k = 0; k < 200; ++k) {
    log.t_s.push_back(k * log.period_s);
    log.u_v.push_back(0.0);
    log.y_m.push_back(0.2);
    // 20 N of net chamber force, below the breakaway's 40 N
    log.p1_pa.push_back(4e5 + 20.0 / 8.04e-4);
    log.p2_pa.push_back(4e5);
  }
  const pneumatics::ActuatorParams p = PrbsExcitation(1.0).pneumatics;
  std::vector<double> y(200);
  SimulatePistonFromPressures(p, 134.0, log, 0, 200, 4, 0.0, y.data());
  for (double v : y) EXPECT_NEAR(v, 0.2, 1e-7);
  // with 60 N it breaks away toward +y
  for (double& pa : log.p1_pa) pa = 4e5 + 60.0 / 8.04e-4;
  SimulatePistonFromPressures(p, 134.0, log, 0, 200, 4, 0.0, y.data());
  EXPECT_GT(y.back(), 0.2 + 1e-3);
}

TEST(FrictionFit, RefusesALogWithoutPressures) {
  LogSignals log = ConfiguredLog();
  log.p1_pa.clear();
  log.p2_pa.clear();
  EXPECT_THROW(FitFrictionFromPressures(log, PrbsExcitation(1.0).pneumatics, 134.0), InputError);
}

}  // namespace
}  // namespace pneumarm::identify
