#include "pneumarm/identify/friction_shape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../support/excitation_log.hpp"
#include "pneumarm/identify/fit_uncertainty.hpp"
#include "pneumarm/identify/piston_fit.hpp"

namespace pneumarm::identify {
namespace {

constexpr double kArea_m2 = 8.04e-4;  // the 32 mm bore of config/robot.yaml
constexpr double kMass_kg = 134.0;
constexpr double kPeriod_s = 0.0018;
// the residual the position's noise alone leaves: y'' of an 11-row local quadratic
// through rows of sd 3 um has sd 2 sigma / (sqrt(858) T^2) = 0.0632 m/s2 (858 = the sum
// of (k^2 - 10)^2 over k = -5..5), times m_E [N]
constexpr double kNoiseResidual_n = 2.0 * 3e-6 / (29.292 * kPeriod_s * kPeriod_s) * kMass_kg;

// a steady sliding friction: exp(-|v / v_s|^delta) Stribeck curve and viscous friction
struct Law {
  double coulomb_n = 25.0;
  double static_excess_n = 12.0;
  double stribeck_m_per_s = 0.015;
  double exponent = 1.0;
  double viscous_n_s_per_m = 250.0;
  double Force_n(double v) const {
    if (v == 0.0) return 0.0;
    const double level =
        coulomb_n + static_excess_n * std::exp(-std::pow(std::abs(v) / stribeck_m_per_s, exponent));
    return (v > 0.0 ? 1.0 : -1.0) * level + viscous_n_s_per_m * v;
  }
};

// a log whose chamber force is the force balance of a piston on the motion
// y = mid + sum a_i sin(w_i t) under `law`, with the sensors' noise (3 um, 400 Pa,
// seeded by `seed`) and the time stamps jittered by up to 15 us, as a logger writes them
LogSignals SyntheticLog(const Law& law, double amplitude_scale, double duration_s,
                        unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> y_noise(0.0, 3e-6), p_noise(0.0, 400.0);
  std::uniform_real_distribution<double> jitter(-15e-6, 15e-6);
  const double amp[2] = {0.08 * amplitude_scale, 0.025 * amplitude_scale};  // [m]
  const double w[2] = {2.0 * M_PI * 0.45, 2.0 * M_PI * 1.7};                // [rad/s]
  LogSignals log;
  const int n = static_cast<int>(duration_s / kPeriod_s);
  for (int k = 0; k < n; ++k) {
    const double t = k * kPeriod_s + (k > 0 ? jitter(rng) : 0.0);
    double y = 0.225, v = 0.0, a = 0.0;
    for (int i = 0; i < 2; ++i) {
      y += amp[i] * std::sin(w[i] * t);
      v += amp[i] * w[i] * std::cos(w[i] * t);
      a -= amp[i] * w[i] * w[i] * std::sin(w[i] * t);
    }
    const double dp_pa = (kMass_kg * a + law.Force_n(v)) / kArea_m2;
    log.t_s.push_back(t);
    log.u_v.push_back(0.0);
    log.y_m.push_back(y + y_noise(rng));
    log.p1_pa.push_back(3.5e5 + 0.5 * dp_pa + p_noise(rng));
    log.p2_pa.push_back(3.5e5 - 0.5 * dp_pa + p_noise(rng));
    log.mass_kg.push_back(kMass_kg);
  }
  log.period_s = kPeriod_s;
  log.piece_starts = {0};
  return log;
}

TEST(FrictionShape, AFastLogPinsTheViscousFrictionWithTheTruthsShapeAdmissible) {
  // speeds to 0.3 m/s, 20 x the Stribeck velocity
  const Law law;
  const FrictionShapeProfile p =
      ProfileFrictionShape(SyntheticLog(law, 1.0, 20.0), kMass_kg, kArea_m2);
  ASSERT_TRUE(p.computed) << p.reason;
  const FrictionShapeEntry& best = p.shapes[p.best];
  std::printf(
      "%zu rows, p99 %.3f m/s; best exponent %.3g v_s %.4g C_f %.4g F_c %.4g; over "
      "the admissible C_f %.4g..%.4g, F_c %.4g..%.4g\n",
      p.rows, p.speed_p99_m_per_s, best.exponent, best.stribeck_velocity_m_per_s,
      best.viscous_n_s_per_m, best.coulomb_n, p.viscous_low_n_s_per_m, p.viscous_high_n_s_per_m,
      p.coulomb_low_n, p.coulomb_high_n);
  EXPECT_GT(p.speed_p99_m_per_s, 0.25);
  EXPECT_TRUE(p.viscous_pinned);
  // every shape the log cannot tell apart gives C_f within 4 % of the truth's, F_c
  // within 15 % (it trades with the Stribeck excess and velocity)
  EXPECT_GT(p.viscous_low_n_s_per_m, 0.96 * law.viscous_n_s_per_m);
  EXPECT_LT(p.viscous_high_n_s_per_m, 1.04 * law.viscous_n_s_per_m);
  EXPECT_GT(p.coulomb_low_n, 0.85 * law.coulomb_n);
  EXPECT_LT(p.coulomb_high_n, 1.15 * law.coulomb_n);
  // the truth's own shape among them (the shape itself the noise leaves open)
  for (const FrictionShapeEntry& e : p.shapes) {
    if (e.exponent == law.exponent) {
      EXPECT_TRUE(e.admissible) << e.cost_increase;
    }
  }
  EXPECT_TRUE(FrictionShapeAdvice(p).empty());
  // no model error left: the residual is the position noise's through y''
  EXPECT_NEAR(p.residual_n / kNoiseResidual_n, 1.0, 0.15) << kNoiseResidual_n;
}

TEST(FrictionShape, ASlowLogLetsTheShapeTradeWithTheViscousFriction) {
  // the same law with the motion 20 x smaller: speeds below 2 Stribeck velocities
  const Law law;
  const FrictionShapeProfile p =
      ProfileFrictionShape(SyntheticLog(law, 1.0 / 20.0, 20.0), kMass_kg, kArea_m2);
  ASSERT_TRUE(p.computed) << p.reason;
  std::printf("%zu rows, p99 %.3f m/s; C_f over the admissible %.4g..%.4g\n", p.rows,
              p.speed_p99_m_per_s, p.viscous_low_n_s_per_m, p.viscous_high_n_s_per_m);
  EXPECT_LT(p.speed_p99_m_per_s, 2.0 * law.stribeck_m_per_s);
  EXPECT_FALSE(p.viscous_pinned);
  // the truth's shape among those the log cannot tell apart, so its C_f in the spread
  EXPECT_LE(p.viscous_low_n_s_per_m, law.viscous_n_s_per_m * 1.05);
  EXPECT_GE(p.viscous_high_n_s_per_m, law.viscous_n_s_per_m * 0.95);
  EXPECT_NE(FrictionShapeAdvice(p).find("does not pin C_f"), std::string::npos);
}

TEST(FrictionShape, AGaussianCurveWithoutViscousFrictionIsReadAsSuch) {
  // pneumarm's own Stribeck shape, a higher Stribeck velocity and no viscous friction
  Law law;
  law.exponent = 2.0;
  law.stribeck_m_per_s = 0.03;
  law.viscous_n_s_per_m = 0.0;
  const FrictionShapeProfile p =
      ProfileFrictionShape(SyntheticLog(law, 1.0, 20.0), kMass_kg, kArea_m2);
  ASSERT_TRUE(p.computed) << p.reason;
  std::printf("C_f over the admissible %.4g..%.4g, F_c %.4g..%.4g\n", p.viscous_low_n_s_per_m,
              p.viscous_high_n_s_per_m, p.coulomb_low_n, p.coulomb_high_n);
  // the noise's share of C_f: 0.25 N s/m per 0.1 N of F_c error over 0.4 m/s
  EXPECT_LT(p.viscous_high_n_s_per_m, 5.0);
  EXPECT_GT(p.coulomb_low_n, 0.95 * law.coulomb_n);
  EXPECT_LT(p.coulomb_high_n, 1.05 * law.coulomb_n);
  EXPECT_NEAR(p.residual_n / kNoiseResidual_n, 1.0, 0.15);
}

TEST(FrictionShape, ALogWithoutPressuresOrSlidingIsNotProfiled) {
  LogSignals log = SyntheticLog(Law{}, 1.0, 2.0);
  log.p1_pa.clear();
  log.p2_pa.clear();
  FrictionShapeProfile p = ProfileFrictionShape(log, kMass_kg, kArea_m2);
  EXPECT_FALSE(p.computed);
  EXPECT_NE(p.reason.find("no chamber pressures"), std::string::npos);
  // a piston at rest: no row slides
  LogSignals rest = SyntheticLog(Law{}, 0.0, 2.0);
  p = ProfileFrictionShape(rest, kMass_kg, kArea_m2);
  EXPECT_FALSE(p.computed);
  EXPECT_NE(p.reason.find("slide faster"), std::string::npos) << p.reason;
  EXPECT_TRUE(FrictionShapeAdvice(p).empty());
}

// the best shape's standard errors against the scatter of its estimates over logs of
// other noise: with the truth's shape the only one profiled (one exponent, v_s on a grid
// of width 1e-9), C_f's and F_c's standard deviation over 16 seeds is what the profile
// says each log has, within the spread 16 draws of a standard deviation leave (a
// chi-square of 15 dof: 0.64..1.37 at 95 %; the bounds below a little wider). The
// residuals per independent row (correlation_rows) had put them at 10 x the scatter:
// y'' of a local quadratic is a high-pass of the position's noise, which averages out
// against regressors that vary slowly; the blocks' sandwich sees that
TEST(FrictionShape, TheBestShapesStandardErrorsAreTheScatterOverTheNoise) {
  const Law law;
  FrictionShapeOptions one;
  one.exponents = {law.exponent};
  one.min_stribeck_velocity_m_per_s = law.stribeck_m_per_s;
  one.max_stribeck_velocity_m_per_s = law.stribeck_m_per_s * (1.0 + 1e-9);
  constexpr int kSeeds = 16;
  double sum_cf = 0.0, sum2_cf = 0.0, sum_fc = 0.0, sum2_fc = 0.0, se_cf = 0.0, se_fc = 0.0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const FrictionShapeProfile p =
        ProfileFrictionShape(SyntheticLog(law, 1.0, 10.0, 100 + seed), kMass_kg, kArea_m2, one);
    ASSERT_TRUE(p.computed) << p.reason;
    const FrictionShapeEntry& best = p.shapes[p.best];
    sum_cf += best.viscous_n_s_per_m;
    sum2_cf += best.viscous_n_s_per_m * best.viscous_n_s_per_m;
    sum_fc += best.coulomb_n;
    sum2_fc += best.coulomb_n * best.coulomb_n;
    se_cf += p.viscous_std_error_n_s_per_m / kSeeds;
    se_fc += p.coulomb_std_error_n / kSeeds;
  }
  const auto sd = [](double sum, double sum2) {
    return std::sqrt((sum2 - sum * sum / kSeeds) / (kSeeds - 1));
  };
  const double sd_cf = sd(sum_cf, sum2_cf), sd_fc = sd(sum_fc, sum2_fc);
  std::printf("C_f: sd over the seeds %.3g, standard error %.3g N s/m; F_c: %.3g, %.3g N\n",
              sd_cf, se_cf, sd_fc, se_fc);
  EXPECT_GT(sd_cf / se_cf, 0.55);
  EXPECT_LT(sd_cf / se_cf, 1.6);
  EXPECT_GT(sd_fc / se_fc, 0.55);
  EXPECT_LT(sd_fc / se_fc, 1.6);
  // the mean: a bias the standard errors do not hold, the local quadratic's (it smooths
  // the force and y'' over 20 ms, and the friction is not linear in the speed): +0.35 %
  // of C_f and +1.3 % of F_c here, a few of the mean's standard errors; the profile's
  // interval (ForceBalanceFriction) holds it in the shapes' spread
  const double bias_cf = sum_cf / kSeeds / law.viscous_n_s_per_m - 1.0;
  const double bias_fc = sum_fc / kSeeds / law.coulomb_n - 1.0;
  std::printf("bias over the seeds: C_f %+.2f %%, F_c %+.2f %%\n", 100 * bias_cf, 100 * bias_fc);
  EXPECT_LT(std::abs(bias_cf), 0.01);
  EXPECT_LT(std::abs(bias_fc), 0.02);
}

// the friction the piston fit holds under kForceBalance: the best shape's, with F_c's
// and C_f's intervals holding the spread over the admissible shapes and the truth
TEST(FrictionShape, TheForceBalancesFrictionIsTheBestShapeWithIntervalsOverTheShapes) {
  const Law law;
  const FrictionShapeProfile p =
      ProfileFrictionShape(SyntheticLog(law, 1.0, 20.0), kMass_kg, kArea_m2);
  ASSERT_TRUE(p.computed) << p.reason;
  const FrictionShapeEntry& best = p.shapes[p.best];
  pneumatics::ActuatorParams base;
  base.friction.stribeck_exponent = 2.0;
  const FrictionFit f = ForceBalanceFriction(p, base);
  EXPECT_EQ(f.params.friction.coulomb_n, best.coulomb_n);
  EXPECT_EQ(f.params.friction.static_n, best.coulomb_n + best.static_excess_n);
  EXPECT_EQ(f.params.friction.viscous_n_s_per_m, best.viscous_n_s_per_m);
  EXPECT_EQ(f.params.friction.stribeck_velocity_m_per_s, best.stribeck_velocity_m_per_s);
  EXPECT_EQ(f.params.friction.stribeck_exponent, best.exponent);
  EXPECT_EQ(f.stribeck_curve, "the force balance's best shape");
  ASSERT_EQ(f.unknowns.size(), 2u);
  const double spread_low[2] = {p.coulomb_low_n, p.viscous_low_n_s_per_m};
  const double spread_high[2] = {p.coulomb_high_n, p.viscous_high_n_s_per_m};
  const double truth[2] = {law.coulomb_n, law.viscous_n_s_per_m};
  EXPECT_EQ(f.unknowns[0].name, "coulomb_n");
  EXPECT_EQ(f.unknowns[1].name, "viscous_n_s_per_m");
  for (int i = 0; i < 2; ++i) {
    const IntervalParts& parts = f.interval[i];
    const double half = 1.96 * parts.total;
    std::printf("%s %.5g +- %.3g (robust %.3g, shapes %.3g); spread %.5g..%.5g, truth %.5g\n",
                f.unknowns[i].name.c_str(), f.values[i], half, parts.robust, parts.mismatch,
                spread_low[i], spread_high[i], truth[i]);
    EXPECT_LE(f.values[i] - half, spread_low[i] + 1e-9);
    EXPECT_GE(f.values[i] + half, spread_high[i] - 1e-9);
    EXPECT_LT(std::abs(f.values[i] - truth[i]), half) << f.unknowns[i].name;
    EXPECT_NEAR(parts.total * parts.total,
                parts.robust * parts.robust + parts.mismatch * parts.mismatch,
                1e-12 * parts.total * parts.total);
    ASSERT_EQ(parts.splits.size(), 1u);
    EXPECT_EQ(parts.splits[0].name, "stribeck_shapes");
    EXPECT_FALSE(f.at_bound[i]);
  }
  EXPECT_GT(best.static_excess_n, 2.0 * p.static_excess_std_error_n);
  // a law without a Stribeck excess: the rows see none, and the curve and its excess
  // stay the base's (the best shape's velocity and exponent say nothing then)
  Law flat = law;
  flat.static_excess_n = 0.0;
  const FrictionShapeProfile q =
      ProfileFrictionShape(SyntheticLog(flat, 1.0, 20.0), kMass_kg, kArea_m2);
  ASSERT_TRUE(q.computed) << q.reason;
  const FrictionFit g = ForceBalanceFriction(q, base);
  std::printf("no excess: best %.3g +- %.2g N\n", q.shapes[q.best].static_excess_n,
              q.static_excess_std_error_n);
  EXPECT_LE(q.shapes[q.best].static_excess_n, 2.0 * q.static_excess_std_error_n);
  EXPECT_EQ(g.params.friction.stribeck_velocity_m_per_s, base.friction.stribeck_velocity_m_per_s);
  EXPECT_EQ(g.params.friction.stribeck_exponent, base.friction.stribeck_exponent);
  EXPECT_NEAR(g.params.friction.static_n - g.params.friction.coulomb_n,
              base.friction.static_n - base.friction.coulomb_n, 1e-12);
  EXPECT_EQ(g.params.friction.coulomb_n, q.shapes[q.best].coulomb_n);
  EXPECT_EQ(g.stribeck_curve, "the profile's (the sliding rows see no Stribeck excess)");
  // the profile's own curve tested: the law's own is admissible and is held with its
  // fit's F_c and C_f; a curve without an excess the rows could see (exponent 3 at 2 mm/s)
  // is rejected, and the best shape's is held
  pneumatics::ActuatorParams own = base;
  own.friction.stribeck_exponent = law.exponent;
  own.friction.stribeck_velocity_m_per_s = law.stribeck_m_per_s;
  const FrictionShapeProfile r = ProfileFrictionShape(SyntheticLog(law, 1.0, 20.0), kMass_kg,
                                                      kArea_m2, FrictionShapeOptionsOf(own));
  ASSERT_TRUE(r.own_shape.feasible);
  EXPECT_TRUE(r.own_shape.admissible) << r.own_shape.cost_increase;
  const FrictionFit h = ForceBalanceFriction(r, own);
  EXPECT_EQ(h.params.friction.coulomb_n, r.own_shape.coulomb_n);
  EXPECT_EQ(h.params.friction.viscous_n_s_per_m, r.own_shape.viscous_n_s_per_m);
  EXPECT_EQ(h.params.friction.stribeck_exponent, law.exponent);
  EXPECT_EQ(h.params.friction.stribeck_velocity_m_per_s, law.stribeck_m_per_s);
  EXPECT_EQ(h.stribeck_curve, "the profile's, admissible to the force balance");
  pneumatics::ActuatorParams far = base;
  far.friction.stribeck_exponent = 3.0;
  far.friction.stribeck_velocity_m_per_s = 0.002;
  // (on 60 s of the log: the test's statistic grows with the rows, and on 20 s this
  // curve lies at the threshold)
  const FrictionShapeProfile w = ProfileFrictionShape(SyntheticLog(law, 1.0, 60.0), kMass_kg,
                                                      kArea_m2, FrictionShapeOptionsOf(far));
  std::printf("the law's own curve: cost increase %.3g; exponent 3 at 2 mm/s: %.3g (threshold "
              "%.3g)\n",
              r.own_shape.cost_increase, w.own_shape.cost_increase, w.threshold);
  EXPECT_FALSE(w.own_shape.admissible);
  const FrictionFit k = ForceBalanceFriction(w, far);
  EXPECT_EQ(k.params.friction.stribeck_velocity_m_per_s,
            w.shapes[w.best].stribeck_velocity_m_per_s);
  EXPECT_EQ(k.params.friction.coulomb_n, w.shapes[w.best].coulomb_n);
  EXPECT_EQ(k.stribeck_curve, "the force balance's best shape");
  // a profile not computed gives the base's friction and no estimate
  const FrictionFit none = ForceBalanceFriction(FrictionShapeProfile{}, base);
  EXPECT_TRUE(none.unknowns.empty());
  EXPECT_EQ(none.params.friction.coulomb_n, base.friction.coulomb_n);
}

TEST(FrictionShape, AGapSplitsTheWindows) {
  // a log with a gap: the windows stay within each piece, so the rows next to the gap
  // are not differentiated across it (a 50 ms gap read as one step would give y'' of
  // metres per second squared and a friction far off)
  const Law law;
  LogSignals log = SyntheticLog(law, 1.0, 10.0);
  const std::size_t cut = log.t_s.size() / 2;
  for (std::size_t k = cut; k < log.t_s.size(); ++k) log.t_s[k] += 0.05;
  log.piece_starts = {0, cut};
  const FrictionShapeProfile p = ProfileFrictionShape(log, kMass_kg, kArea_m2);
  ASSERT_TRUE(p.computed) << p.reason;
  EXPECT_NEAR(p.residual_n / kNoiseResidual_n, 1.0, 0.15);
}

// the configured plant (MuJoCo, the LuGre friction with its bristle, the sensors' noise
// and quantisation), 20 s of each shipped excitation: the 40 ms bits do not pin C_f, the
// 100 ms bits do, each with the truth inside the spread
TEST(FrictionShape, TheConfiguredPlantsLogsOfTheTwoShippedExcitations) {
  experiment::ExperimentSpec fast = experiment::LoadExperiment(testing::FrictionExperimentFile());
  fast.duration_s = 20.0;
  const pneumatics::ActuatorParams& truth = fast.pneumatics;
  const double c_f = truth.friction.viscous_n_s_per_m;
  const double area = truth.cylinder.area_m2;
  const LogSignals fast_log = testing::RunLog(fast, "excitation_friction_134");
  const LogSignals slow_log = testing::RunLog(testing::PrbsExcitation(20.0), "excitation_prbs_134");
  const FrictionShapeProfile f = ProfileFrictionShape(fast_log, LogMass_kg(fast_log), area);
  const FrictionShapeProfile s = ProfileFrictionShape(slow_log, LogMass_kg(slow_log), area);
  ASSERT_TRUE(f.computed) << f.reason;
  ASSERT_TRUE(s.computed) << s.reason;
  std::printf(
      "100 ms bits: %zu rows to %.0f mm/s, C_f %.4g..%.4g, F_c %.4g..%.4g; 40 ms bits: "
      "%zu rows to %.0f mm/s, C_f %.4g..%.4g (truth %.5g, %.4g)\n",
      f.rows, 1e3 * f.speed_p99_m_per_s, f.viscous_low_n_s_per_m, f.viscous_high_n_s_per_m,
      f.coulomb_low_n, f.coulomb_high_n, s.rows, 1e3 * s.speed_p99_m_per_s, s.viscous_low_n_s_per_m,
      s.viscous_high_n_s_per_m, c_f, truth.friction.coulomb_n);
  EXPECT_TRUE(f.viscous_pinned);
  EXPECT_GT(f.viscous_low_n_s_per_m, 0.95 * c_f);
  EXPECT_LT(f.viscous_high_n_s_per_m, 1.08 * c_f);
  EXPECT_LE(f.coulomb_low_n, truth.friction.coulomb_n);
  EXPECT_GE(f.coulomb_high_n, truth.friction.coulomb_n);
  EXPECT_GT(f.speed_p99_m_per_s, 4.0 * truth.friction.stribeck_velocity_m_per_s);
  EXPECT_FALSE(s.viscous_pinned);
  EXPECT_LE(s.viscous_low_n_s_per_m, c_f);
  EXPECT_GE(s.viscous_high_n_s_per_m, c_f);
}

}  // namespace
}  // namespace pneumarm::identify
