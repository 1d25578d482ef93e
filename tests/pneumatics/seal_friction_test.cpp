#include "pneumarm/pneumatics/seal_friction.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "pneumarm/input_error.hpp"
#include "pneumarm/pneumatics/pneumatic_actuator.hpp"

namespace pneumarm::pneumatics {
namespace {

constexpr double kAtm = 1.01325e5;  // Pa
constexpr double kDt = 4.5e-4;  // s, the pneumatic sub-step of the Table 3 runs (1.8 ms / 4)

TEST(SealFriction, ZeroCoefficientIsThePressureIndependentFriction) {
  const ActuatorParams p;  // k = 0
  ActuatorState s = InitialState(p);
  for (double pa : {1.2e5, 3.85e5, 5.9e5}) {
    s.pressure_a_pa = pa;
    s.pressure_b_pa = 7.0e5 - pa;
    const FrictionParams f = FrictionAt(p, s);
    EXPECT_EQ(f.coulomb_n, p.friction.coulomb_n);
    EXPECT_EQ(f.static_n, p.friction.static_n);
    for (double v : {-0.05, 0.0, 1e-4, 0.2}) {
      s.bristle_m = 1e-5;
      EXPECT_EQ(PistonForce_n(p, s, v), p.cylinder.area_m2 * (s.pressure_a_pa - s.pressure_b_pa) -
                                            FrictionForce_n(p.friction, s.bristle_m, v));
    }
  }
}

TEST(SealFriction, CoulombAndBreakawayRiseByTheCoefficientTimesTheGaugeSum) {
  FrictionParams p;
  p.pressure_coefficient_n_per_pa = 2.0e-5;  // 2 N per bar
  // both chambers at P0: gauge sum 2 (3.85e5 - 1.01325e5) = 5.67e5 Pa, +11.3 N
  const FrictionParams at_p0 = FrictionAtPressures(p, 3.85e5, 3.85e5, kAtm);
  EXPECT_NEAR(at_p0.coulomb_n, 25.0 + 2.0e-5 * 5.6735e5, 1e-9);
  EXPECT_NEAR(at_p0.static_n, 40.0 + 2.0e-5 * 5.6735e5, 1e-9);
  // linear: twice the gauge sum, twice the rise
  const FrictionParams high = FrictionAtPressures(p, 3.85e5 + 2.8367e5, 3.85e5 + 2.8368e5, kAtm);
  EXPECT_NEAR(high.coulomb_n - 25.0, 2.0 * (at_p0.coulomb_n - 25.0), 1e-6);
  // only the sum counts, and a vented cylinder (or below atmosphere) has F_c0
  EXPECT_DOUBLE_EQ(FrictionAtPressures(p, 5.0e5, 2.7e5, kAtm).coulomb_n,
                   FrictionAtPressures(p, 3.85e5, 3.85e5, kAtm).coulomb_n);
  EXPECT_EQ(FrictionAtPressures(p, kAtm, kAtm, kAtm).coulomb_n, 25.0);
  EXPECT_EQ(FrictionAtPressures(p, 0.8e5, 0.9e5, kAtm).static_n, 40.0);
  // the steady sliding friction follows the raised Stribeck curve
  EXPECT_NEAR(SteadySlidingFriction_n(at_p0, 1.0) - SteadySlidingFriction_n(p, 1.0),
              2.0e-5 * 5.6735e5, 1e-9);
}

TEST(SealFriction, SlidingPistonSettlesOnTheFrictionOfItsChamberPressures) {
  // the piston slides at 0.05 m/s, valve centred: the LuGre bristle, advanced with the
  // pressure-dependent curve, settles on g(v) of the pressures it sees
  ActuatorParams p;
  p.friction.pressure_coefficient_n_per_pa = 3.0e-5;
  ActuatorState s = InitialState(p);
  const double v = 0.05;
  double y = 0.15;
  for (int i = 0; i < 400; ++i) {
    s = Advance(p, s, 0.0, y, v, kDt).state;
    y += v * kDt;
  }
  const FrictionParams now = FrictionAt(p, s);
  const double expected = SteadySlidingFriction_n(now, v);
  const double force =
      p.cylinder.area_m2 * (s.pressure_a_pa - s.pressure_b_pa) - PistonForce_n(p, s, v);
  EXPECT_NEAR(force, expected, 0.02);
  // which is well above the unpressurised friction
  EXPECT_GT(force, SteadySlidingFriction_n(p.friction, v) + 15.0);
}

TEST(SealFriction, RejectsANegativeOrHugeCoefficient) {
  FrictionParams p;
  for (double k : {-1e-6, 2e-3, std::nan("")}) {
    p.pressure_coefficient_n_per_pa = k;
    EXPECT_THROW(Validate(p), InputError) << k;
  }
  p.pressure_coefficient_n_per_pa = 1e-5;
  EXPECT_NO_THROW(Validate(p));
}

}  // namespace
}  // namespace pneumarm::pneumatics
