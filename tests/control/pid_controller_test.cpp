// PID on eq. 5: the four closed-loop poles where the repeated-pair design puts them
// (their sum fixed at -a2 whatever the gains), no steady error on a ramp-like
// reference, the anti-windup and the dead-zone inverse.

#include "pneumarm/control/pid_controller.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "../support/linear_loop.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::control {
namespace {

using pneumarm::testing::LinearPlantBase;
using pneumarm::testing::SimulateLinearLoop;

// eigenvalues of eq. 5 with the integrator state z' = -y under
// u = -(kp y + kd y') + ki z  (x = [y, y', y'', z], reference 0)
Eigen::Vector4cd PidLoopPoles(const LinearModel& m, const PidGains& g) {
  Eigen::Matrix4d a;
  a << 0, 1, 0, 0,
       0, 0, 1, 0,
       -m.b0 * g.kp, -m.a1 - m.b0 * g.kd, -m.a2, m.b0 * g.ki,
       -1, 0, 0, 0;
  return a.eigenvalues();
}

TEST(PidController, PolesAreTheRepeatedPairOfEqualRealParts) {
  const PidConfig law;
  PidController pid(LinearPlantBase(), law);
  const LinearModel m = Eq5(PlantModelParams{}, law.design_mass_kg);
  const Eigen::Vector4cd poles = PidLoopPoles(m, pid.gains());
  const double wn = law.natural_frequency_rad_s;
  const double sigma = m.a2 / 4.0, wd = std::sqrt(wn * wn - sigma * sigma);
  for (int i = 0; i < 4; ++i) {
    // a repeated pair splits numerically by ~sqrt(eps)
    EXPECT_NEAR(poles(i).real(), -sigma, 1e-5) << poles(i);
    EXPECT_NEAR(std::abs(poles(i).imag()), wd, 1e-5) << poles(i);
  }
  // the sum no gain moves
  EXPECT_NEAR(poles.sum().real(), -m.a2, 1e-9);
}

TEST(PidController, StableFromTheLightestMassToTheRouthBoundAboveTheDesignMass) {
  const PidConfig law;
  PidController pid(LinearPlantBase(), law);
  const LinearModel at_design = Eq5(PlantModelParams{}, law.design_mass_kg);
  const double wn = law.natural_frequency_rad_s;
  const double bound_kg =
      law.design_mass_kg * (1.0 + at_design.a2 * at_design.a2 / (4.0 * wn * wn));
  auto max_real = [&](double m) {
    return PidLoopPoles(Eq5(PlantModelParams{}, m), pid.gains()).real().maxCoeff();
  };
  for (double m : {86.5, 134.0, 180.5, 0.99 * bound_kg}) EXPECT_LT(max_real(m), 0.0) << m;
  EXPECT_GT(max_real(1.01 * bound_kg), 0.0);
}

TEST(PidController, RefusesAFrequencyThatNeedsANegativeDerivativeGain) {
  PidConfig law;
  law.natural_frequency_rad_s = 3.0;  // under sqrt((a1 - a2^2/4) / 2) = 3.2 rad/s
  EXPECT_THROW(PidController(LinearPlantBase(), law), InputError);
  law.natural_frequency_rad_s = 3.9;
  EXPECT_NO_THROW(PidController(LinearPlantBase(), law));
}

TEST(PidController, NoSteadyErrorAfterAMoveAndTheDesignedDecay) {
  // a type-2 loop: the error vanishes at rest; its envelope decays as exp(-a2 t / 4)
  const Trajectory move({TrajectorySegment::MinimumJerk(0.0, 5.0, 0.1, 0.2),
                         TrajectorySegment::Plateau(5.0, 45.0, 0.2)});
  // at a 0.1 ms period, so that the lightly damped pair (zeta = a2 / (4 wn) = 0.1) is
  // the continuous design's; the 1.8 ms loop's delays take some of its damping
  PvaConfig base = LinearPlantBase();
  base.differentiator.period_s = 1e-4;
  PidController pid(base, PidConfig{});
  const Eigen::VectorXd e = SimulateLinearLoop(pid, 180.5, 45.0, move, 0.1);
  const double sigma = Eq5(PlantModelParams{}, 180.5).a2 / 4.0;
  const int per_s = static_cast<int>(std::lround(1.0 / pid.period_s()));
  auto peak_over = [&](double t0, double t1) {
    return e.segment(static_cast<int>(t0 * per_s), static_cast<int>((t1 - t0) * per_s))
        .cwiseAbs()
        .maxCoeff();
  };
  const double early = peak_over(10.0, 15.0), late = peak_over(30.0, 35.0);
  // 20 s apart: a repeated pair decays as t exp(-sigma t), so the peaks' ratio is
  // exp(-20 sigma) times about 32.5 / 12.5
  const double rate = (std::log(early / late) + std::log(32.5 / 12.5)) / 20.0;
  EXPECT_NEAR(rate, sigma, 0.1 * sigma) << early << " " << late;
  EXPECT_LT(std::abs(e(e.size() - 1)), 1e-3 * 0.1);
}

TEST(PidController, AntiWindupHoldsTheIntegratorWhileSaturated) {
  PvaConfig base = LinearPlantBase();
  base.dead_zone.saturation_v = 0.5;
  PidConfig law;
  law.integral_limit_v = 1.0;
  PidController pid(base, law);
  // 100 mm behind the reference: kp e alone is beyond 0.5 V... after the integrator
  // has reached it; afterwards it stays
  double before = 0.0;
  int held = 0;
  for (int k = 0; k < 2000; ++k) {
    pid.Step({k * pid.period_s(), 0.0, 0.1, 0.0, 0.0, 134.0});
    const PidTelemetry& t = pid.telemetry();
    EXPECT_LE(std::abs(t.integral_v), law.integral_limit_v);
    if (!t.integrating) {
      ++held;
      EXPECT_EQ(t.integral_v, before);
    }
    before = t.integral_v;
    EXPECT_LE(std::abs(t.u_v), 0.5);
  }
  EXPECT_GT(held, 1000);
}

TEST(PidController, CommandPassesTheDeadZoneInverse) {
  PvaConfig base;
  base.dead_zone.dead_zone_estimate_v = 0.25;
  PidController pid(base, PidConfig{});
  pid.Step({0.0, 0.0, 0.1, 0.0, 0.0, 134.0});
  const PidTelemetry& t = pid.telemetry();
  ASSERT_GT(t.u_pid_v, base.dead_zone.linear_band_v);
  EXPECT_NEAR(t.u_v, t.u_pid_v + 0.25, 1e-12);
}

}  // namespace
}  // namespace pneumarm::control
