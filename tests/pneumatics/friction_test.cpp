#include "pneumarm/pneumatics/friction.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pneumarm/input_error.hpp"

namespace pneumarm::pneumatics {
namespace {

// a 50 kg mass pushed against the friction by a force ramped up over the first half
// of `duration` [s] and then held; returns the displacement [m] at the end and the
// final velocity through *velocity
double PushMass(const FrictionParams& p, double force_n, double duration_s, double* velocity) {
  const double mass_kg = 50.0;
  const double h = 1e-5;
  double x = 0.0;
  double v = 0.0;
  double z = 0.0;
  const int n = static_cast<int>(duration_s / h);
  for (int i = 0; i < n; ++i) {
    const double f = force_n * std::min(1.0, 2.0 * i / n);
    v += h * (f - FrictionForce_n(p, z, v)) / mass_kg;
    z = AdvanceBristle(p, z, v, h);
    x += h * v;
  }
  *velocity = v;
  return x;
}

TEST(Friction, LuGreSticksBelowTheBreakawayForce) {
  const FrictionParams p;
  double v = 0.0;
  const double x = PushMass(p, 0.9 * p.static_n, 1.0, &v);
  // presliding only: quasi-statically dz/dx = 1 - sigma0 z / F_s, so the bristles carry
  // F = 0.9 F_s after x = (F_s / sigma0) ln(1 / (1 - 0.9)) = 92 um; the ramp's
  // dynamics add a little
  const double presliding_m = p.static_n / p.bristle_stiffness_n_per_m * std::log(10.0);
  EXPECT_GT(x, 0.8 * presliding_m);
  EXPECT_LT(x, 1.5 * presliding_m);
  EXPECT_LT(std::fabs(v), 1e-4);
}

TEST(Friction, LuGreSlidesAboveTheBreakawayForce) {
  const FrictionParams p;
  double v = 0.0;
  const double x = PushMass(p, 1.2 * p.static_n, 1.0, &v);
  EXPECT_GT(x, 1e-3);
  EXPECT_GT(v, 1e-3);
}

TEST(Friction, LuGreAtConstantVelocityTracesTheStribeckCurve) {
  const FrictionParams p;
  for (double v : {-0.2, -0.02, -0.005, 0.001, 0.01, 0.02, 0.05, 0.3}) {
    double z = 0.0;
    for (int i = 0; i < 20000; ++i) z = AdvanceBristle(p, z, v, 1e-4);
    EXPECT_NEAR(FrictionForce_n(p, z, v), SteadySlidingFriction_n(p, v), 1e-11) << v;
  }
  // the curve itself: F_s at rest, F_c + C_f v far above v_s
  EXPECT_NEAR(StribeckCurve_n(p, 0.0), p.static_n, 1e-12);
  EXPECT_NEAR(SteadySlidingFriction_n(p, 0.5), p.coulomb_n + p.viscous_n_s_per_m * 0.5, 1e-9);
}

// the generalised curve against its closed form: the default exponent 2 is the
// Gaussian the model had before the exponent, to the bit; 1 the exponential
TEST(Friction, TheStribeckExponentShapesTheCurveAsItsClosedForm) {
  FrictionParams p;
  const double excess = p.static_n - p.coulomb_n, vs = p.stribeck_velocity_m_per_s;
  for (double v : {-0.05, -0.02, -0.003, 0.0, 0.001, 0.01, 0.02, 0.04, 0.2}) {
    const double x = v / vs;
    EXPECT_EQ(StribeckCurve_n(p, v), p.coulomb_n + excess * std::exp(-x * x)) << v;
  }
  p.stribeck_exponent = 1.0;
  for (double v : {-0.05, -0.02, -0.003, 0.0, 0.001, 0.01, 0.02, 0.04, 0.2}) {
    EXPECT_NEAR(StribeckCurve_n(p, v), p.coulomb_n + excess * std::exp(-std::fabs(v) / vs), 1e-12)
        << v;
  }
  // at v_s every shape has fallen by the same share 1 - 1/e; below it the exponential
  // lies under the Gaussian, above it over it (its long tail)
  EXPECT_NEAR(StribeckCurve_n(p, vs), p.coulomb_n + excess / std::exp(1.0), 1e-12);
  FrictionParams gauss;
  EXPECT_LT(StribeckCurve_n(p, 0.5 * vs), StribeckCurve_n(gauss, 0.5 * vs));
  EXPECT_GT(StribeckCurve_n(p, 2.0 * vs), StribeckCurve_n(gauss, 2.0 * vs));
  p.stribeck_exponent = 0.5;
  EXPECT_NEAR(StribeckCurve_n(p, 4.0 * vs), p.coulomb_n + excess * std::exp(-2.0), 1e-12);
}

// LuGre's steady sliding with the exponential curve, by a second formulation: the
// bristle's ODE dz/dt = v - sigma0 |v| z / g(v) integrated by classical Runge-Kutta at
// a small step (BristleRate_m_per_s) and by the model's implicit Euler (AdvanceBristle)
// both settle on F = F_c + (F_s - F_c) exp(-|v| / v_s) + C_f v, written out here
TEST(Friction, LuGreSlidesOnTheExponentialCurveAtConstantVelocity) {
  FrictionParams p;
  p.stribeck_exponent = 1.0;
  p.stribeck_velocity_m_per_s = 0.0156;
  p.coulomb_n = 24.7;
  p.static_n = 31.85;
  p.viscous_n_s_per_m = 201.3;
  for (double v : {-0.08, -0.01, 0.002, 0.0156, 0.03, 0.1}) {
    const double closed = (v > 0.0 ? 1.0 : -1.0) *
                              (p.coulomb_n + (p.static_n - p.coulomb_n) *
                                                 std::exp(-std::fabs(v) / p.stribeck_velocity_m_per_s)) +
                          p.viscous_n_s_per_m * v;
    // 30 relaxation lengths of the bristle (g / sigma0 over |v|), whatever v
    const double settle_s = 30.0 * p.static_n / p.bristle_stiffness_n_per_m / std::fabs(v);
    const int n = 20000;
    const double h = settle_s / n;
    double z_rk = 0.0, z_ie = 0.0;
    for (int i = 0; i < n; ++i) {
      const double k1 = BristleRate_m_per_s(p, z_rk, v);
      const double k2 = BristleRate_m_per_s(p, z_rk + 0.5 * h * k1, v);
      const double k3 = BristleRate_m_per_s(p, z_rk + 0.5 * h * k2, v);
      const double k4 = BristleRate_m_per_s(p, z_rk + h * k3, v);
      z_rk += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      z_ie = AdvanceBristle(p, z_ie, v, h);
    }
    EXPECT_NEAR(FrictionForce_n(p, z_rk, v), closed, 1e-6) << v;
    EXPECT_NEAR(FrictionForce_n(p, z_ie, v), closed, 1e-6) << v;
    EXPECT_NEAR(SteadySlidingFriction_n(p, v), closed, 1e-9) << v;
  }
}

TEST(Friction, StribeckMapMatchesTheSteadyCurveWhenSliding) {
  FrictionParams p;
  p.model = FrictionModel::kStribeck;
  for (double v : {-0.1, 0.02, 0.3}) {
    EXPECT_NEAR(FrictionForce_n(p, 0.0, v), SteadySlidingFriction_n(p, v), 1e-6) << v;
  }
  EXPECT_EQ(FrictionForce_n(p, 0.0, 0.0), 0.0);
}

TEST(Friction, ViscousIsTable1Cf) {
  FrictionParams p;
  p.model = FrictionModel::kViscous;
  EXPECT_DOUBLE_EQ(FrictionForce_n(p, 0.0, 0.1), 26.655);
  EXPECT_EQ(AdvanceBristle(p, 0.0, 0.1, 1e-3), 0.0);
}

TEST(Friction, RejectsStaticBelowCoulomb) {
  FrictionParams p;
  p.static_n = 10.0;
  EXPECT_THROW(Validate(p), InputError);
  p = FrictionParams{};
  p.viscous_n_s_per_m = -1.0;
  EXPECT_THROW(Validate(p), InputError);
  EXPECT_NO_THROW(Validate(FrictionParams{}));
  p = FrictionParams{};
  p.stribeck_exponent = 0.1;
  EXPECT_THROW(Validate(p), InputError);
  p.stribeck_exponent = 6.0;
  EXPECT_THROW(Validate(p), InputError);
  // the message's range is kMinStribeckExponent's and kMaxStribeckExponent's
  try {
    Validate(p);
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "pneumatics.friction.stribeck_exponent: expected an exponent in "
                           "[0.25, 5], got 6");
  }
  p.stribeck_exponent = 1.0;
  EXPECT_NO_THROW(Validate(p));
}

// the bristle carried along a displacement the step that advanced it did not know of
TEST(Friction, ShiftBristleMovesAStuckBristleWithThePistonAndLeavesSteadySlidingAlone) {
  const FrictionParams p;
  // stuck: the bristle is a spring on the piston's position
  EXPECT_DOUBLE_EQ(ShiftBristle(p, 5e-6, 0.0, 3e-6), 8e-6);
  EXPECT_DOUBLE_EQ(ShiftBristle(p, 5e-6, 0.0, -3e-6), 2e-6);
  // steady sliding at +-v: z = +-g(v) / sigma0, which a further displacement keeps
  const double v = 0.05;
  const double z_steady = StribeckCurve_n(p, v) / p.bristle_stiffness_n_per_m;
  EXPECT_NEAR(ShiftBristle(p, z_steady, v, 2e-6), z_steady, 1e-18);
  EXPECT_NEAR(ShiftBristle(p, z_steady, v, -2e-6), z_steady, 1e-18);
  EXPECT_NEAR(ShiftBristle(p, -z_steady, -v, 2e-6), -z_steady, 1e-18);
  // never beyond the breakaway deflection F_s / sigma0
  EXPECT_DOUBLE_EQ(ShiftBristle(p, 30e-6, 0.0, 1e-3), 40e-6);
  EXPECT_DOUBLE_EQ(ShiftBristle(p, -30e-6, 0.0, -1e-3), -40e-6);
  // no bristle in the other laws
  FrictionParams viscous;
  viscous.model = FrictionModel::kViscous;
  EXPECT_EQ(ShiftBristle(viscous, 0.0, 0.0, 1e-6), 0.0);
}

// a step of 1.8 ms that assumed the start velocity, shifted by what the end velocity
// added, lands near where the step with the end velocity lands: the shift is first
// order in the velocity change (within a fifth of the difference near stiction, half
// of it where the step's own decay h sigma0 |v| / g(v) reaches 0.4)
TEST(Friction, ShiftBristleCorrectsTheStepToTheVelocityThatMovedThePiston) {
  const FrictionParams p;
  const double h = 1.8e-3;
  for (const double v_start : {0.0, 1e-3, 5e-3, -2e-3}) {
    for (const double dv : {2e-3, -1e-3, 4e-3}) {
      const double z0 = 4e-6;
      const double moved = AdvanceBristle(p, z0, v_start + dv, h);
      const double assumed = AdvanceBristle(p, z0, v_start, h);
      const double shifted = ShiftBristle(p, assumed, v_start + dv, h * dv);
      const double share = std::abs(v_start) < 2e-3 && std::abs(dv) <= 2e-3 ? 0.2 : 0.5;
      EXPECT_LT(std::abs(shifted - moved), share * std::abs(assumed - moved))
          << "v " << v_start << " dv " << dv << ": moved " << moved << ", assumed " << assumed
          << ", shifted " << shifted;
    }
  }
}

// the two bristle damping laws: the constant sigma1 (the default) and Canudas de Wit et
// al.'s sigma1 exp(-(v / v_d)^2) at v_d = 5 mm/s
FrictionParams WithDampingVelocity(double decay_velocity_m_per_s) {
  FrictionParams p;
  p.bristle_damping_velocity_m_per_s = decay_velocity_m_per_s;
  return p;
}

TEST(Friction, TheVelocityDependentBristleDampingFadesWithTheVelocity) {
  const FrictionParams constant;
  EXPECT_EQ(BristleDamping_n_s_per_m(constant, 0.3), constant.bristle_damping_n_s_per_m);
  const FrictionParams p = WithDampingVelocity(0.005);
  EXPECT_EQ(BristleDamping_n_s_per_m(p, 0.0), p.bristle_damping_n_s_per_m);
  EXPECT_NEAR(BristleDamping_n_s_per_m(p, -0.005), p.bristle_damping_n_s_per_m / std::exp(1.0),
              1e-9);
  EXPECT_LT(BristleDamping_n_s_per_m(p, 0.03), 1e-9);
  // the default leaves the force as sigma0 z + sigma1 dz/dt + C_f v to the bit
  const double z = 7e-6, v = 0.013;
  EXPECT_EQ(FrictionForce_n(constant, z, v),
            constant.bristle_stiffness_n_per_m * z +
                constant.bristle_damping_n_s_per_m * BristleRate_m_per_s(constant, z, v) +
                constant.viscous_n_s_per_m * v);
  FrictionParams negative = WithDampingVelocity(-1e-3);
  EXPECT_THROW(Validate(negative), InputError);
}

// a 50 kg mass pushed from rest by a constant force beyond F_s reaches the velocity at
// which the force balances the steady sliding friction F = g(v) + C_f v, under both laws
// (the closed form's g written out here; the velocity found by bisection)
TEST(Friction, BothDampingLawsSlideAtTheSteadyFrictionsVelocity) {
  for (const double decay_velocity : {0.0, 0.005}) {
    const FrictionParams p = WithDampingVelocity(decay_velocity);
    const auto closed_form_n = [&](double v) {
      const double x = v / p.stribeck_velocity_m_per_s;
      return p.coulomb_n + (p.static_n - p.coulomb_n) * std::exp(-x * x) +
             p.viscous_n_s_per_m * v;
    };
    for (const double force_n : {45.0, 60.0, 120.0}) {
      const double mass_kg = 50.0, h = 1e-5;
      double v = 0.0, z = 0.0;
      // 5 s: 27 time constants m / C_f of the viscous approach
      for (int i = 0; i < 500000; ++i) {
        v += h * (force_n - FrictionForce_n(p, z, v)) / mass_kg;
        z = AdvanceBristle(p, z, v, h);
      }
      double lo = 1e-3, hi = 1.0;
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (closed_form_n(mid) < force_n ? lo : hi) = mid;
      }
      EXPECT_NEAR(v, lo, 1e-6 * lo) << "v_d " << decay_velocity << ", " << force_n << " N";
      EXPECT_NEAR(FrictionForce_n(p, z, v), force_n, 1e-6) << decay_velocity;
    }
  }
}

// the stuck piston: small motions keep |v| z far below g(v) / sigma0 and |v| far below
// v_d, so the bristle is the linear spring-damper m x'' + (sigma1 + C_f) x' + sigma0 x = 0
// under both laws, zeta = (sigma1 + C_f) / (2 sqrt(sigma0 m)) (0.141 at 134 kg); the
// damping ratio of a simulated ring-down from its log decrement over three periods
double RingDownDampingRatio(const FrictionParams& p, double mass_kg) {
  const double h = 1e-6;
  double x = 0.0, v = 1e-6, z = 0.0;
  // the positive excursions' maxima, where v turns from + to -
  std::vector<double> peak;
  while (peak.size() < 4) {
    const double rate = BristleRate_m_per_s(p, z, v);
    const double v_next = v - h * FrictionForce_n(p, z, v) / mass_kg;
    x += h * v_next;
    z += h * rate;
    if (v > 0.0 && v_next <= 0.0) peak.push_back(x);
    v = v_next;
  }
  const double decrement = std::log(peak[0] / peak[3]) / 3.0;
  return decrement / std::sqrt(4.0 * M_PI * M_PI + decrement * decrement);
}

TEST(Friction, TheStuckPistonRingsDownAtTheLinearisedDampingRatioUnderBothLaws) {
  for (const double mass_kg : {86.5, 180.5}) {
    const FrictionParams constant;
    const double linear = (constant.bristle_damping_n_s_per_m + constant.viscous_n_s_per_m) /
                          (2.0 * std::sqrt(constant.bristle_stiffness_n_per_m * mass_kg));
    const double zeta_constant = RingDownDampingRatio(constant, mass_kg);
    const double zeta_decaying = RingDownDampingRatio(WithDampingVelocity(0.005), mass_kg);
    EXPECT_NEAR(zeta_constant, linear, 0.01 * linear) << mass_kg;
    EXPECT_NEAR(zeta_decaying, zeta_constant, 1e-4 * zeta_constant) << mass_kg;
  }
}

// the friction only takes energy: over a cycle of a prescribed sinusoidal velocity the
// work F v dt it does against the motion is positive for both laws, from presliding
// (0.1 mm/s) to sliding (0.3 m/s), at 1-50 Hz (the cycle after two of run-in)
TEST(Friction, TheFrictionsWorkOverACycleIsNeverNegative) {
  for (const double decay_velocity : {0.0, 0.005}) {
    const FrictionParams p = WithDampingVelocity(decay_velocity);
    for (const double amplitude : {1e-4, 1e-3, 5e-3, 0.02, 0.05, 0.3}) {
      for (const double frequency_hz : {1.0, 10.0, 50.0}) {
        const int per_cycle = 20000;
        const double h = 1.0 / (frequency_hz * per_cycle);
        double z = 0.0, work_j = 0.0;
        for (int i = 0; i < 3 * per_cycle; ++i) {
          const double v = amplitude * std::sin(2.0 * M_PI * frequency_hz * (i + 0.5) * h);
          const double z_next = AdvanceBristle(p, z, v, h);
          if (i >= 2 * per_cycle) {
            // the force at the step's end, as the implicit step has it
            work_j += h * FrictionForce_n(p, z_next, v) * v;
          }
          z = z_next;
        }
        EXPECT_GT(work_j, 0.0) << "v_d " << decay_velocity << ", " << amplitude << " m/s, "
                               << frequency_hz << " Hz";
      }
    }
  }
}

}  // namespace
}  // namespace pneumarm::pneumatics
