#include "pneumarm/pneumatics/valve_hysteresis.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "pneumarm/input_error.hpp"
#include "pneumarm/pneumatics/pneumatic_actuator.hpp"

namespace pneumarm::pneumatics {
namespace {

constexpr double kDt = 4.5e-4;  // s, the pneumatic sub-step of the Table 3 runs (1.8 ms / 4)
constexpr double kMid = 0.225;  // m, mid-stroke

TEST(ValveHysteresis, PlayHoldsItsOutputUntilTheInputPushesIt) {
  // width 0 is the identity
  for (double x : {-0.7, 0.0, 0.3}) EXPECT_EQ(PlayOperator(0.0, 0.1, x), x);
  // inside the band the output stays; beyond it the output trails by half the width
  EXPECT_EQ(PlayOperator(0.04, 0.1, 0.115), 0.1);
  EXPECT_EQ(PlayOperator(0.04, 0.1, 0.085), 0.1);
  EXPECT_DOUBLE_EQ(PlayOperator(0.04, 0.1, 0.2), 0.18);
  EXPECT_DOUBLE_EQ(PlayOperator(0.04, 0.1, -0.2), -0.18);
}

// drives the actuator (piston held) with a slow triangle of command and records the
// spool at u = +1 V on the way up and on the way down
struct Sweep {
  double spool_up = 0.0;
  double spool_down = 0.0;
  double spool_at_reversal = 0.0;
  double spool_after_small_return = 0.0;
};

Sweep SlowSweep(const ActuatorParams& p) {
  const double rate_v_per_s = 0.5;
  ActuatorState s = InitialState(p);
  Sweep out;
  double u = -2.0;
  // settle at -2 V, then up to +2 V
  for (int i = 0; i < 200; ++i) s = Advance(p, s, u, kMid, 0.0, kDt).state;
  while (u < 2.0) {
    u += rate_v_per_s * kDt;
    s = Advance(p, s, u, kMid, 0.0, kDt).state;
    if (std::fabs(u - 1.0) < 0.5 * rate_v_per_s * kDt) out.spool_up = s.spool;
  }
  for (int i = 0; i < 200; ++i) s = Advance(p, s, u, kMid, 0.0, kDt).state;
  out.spool_at_reversal = s.spool;
  // back by 0.15 V and hold
  const double u_top = u;
  while (u > u_top - 0.15) {
    u -= rate_v_per_s * kDt;
    s = Advance(p, s, u, kMid, 0.0, kDt).state;
  }
  for (int i = 0; i < 200; ++i) s = Advance(p, s, u, kMid, 0.0, kDt).state;
  out.spool_after_small_return = s.spool;
  while (u > -2.0) {
    u -= rate_v_per_s * kDt;
    s = Advance(p, s, u, kMid, 0.0, kDt).state;
    if (std::fabs(u - 1.0) < 0.5 * rate_v_per_s * kDt) out.spool_down = s.spool;
  }
  return out;
}

TEST(ValveHysteresis, SlowCommandSweepTracesALoopOfThePlayWidth) {
  ActuatorParams p;
  p.valve.hysteresis_fraction = 0.04;  // 0.2 V of command
  const Sweep h = SlowSweep(p);
  // the 100 Hz spool lags a 0.1 /s reference sweep by 0.1 / (2 pi 100) = 1.6e-4; the
  // sample at 1 V is within half a step of command (1.1e-4 V, 2.3e-5 of spool)
  const double lag = 0.1 / (2.0 * M_PI * 100.0);
  EXPECT_NEAR(h.spool_up, 0.2 - 0.02 - lag, 5e-5);
  EXPECT_NEAR(h.spool_down, 0.2 + 0.02 + lag, 5e-5);
  // a return of 0.15 V, less than the play's 0.2 V, leaves the spool where it was
  EXPECT_NEAR(h.spool_after_small_return, h.spool_at_reversal, 1e-12);
  // the ideal valve has no loop beyond the spool's lag, and follows the return
  const Sweep ideal = SlowSweep(ActuatorParams{});
  EXPECT_NEAR(ideal.spool_down - ideal.spool_up, 2.0 * lag, 1e-4);
  EXPECT_NEAR(ideal.spool_at_reversal - ideal.spool_after_small_return, 0.15 / 5.0, 1e-4);
}

TEST(ValveHysteresis, VanishingPlayIsTheIdealValve) {
  ActuatorParams play;
  play.valve.hysteresis_fraction = 1e-12;
  const ActuatorParams ideal;
  ActuatorState a = InitialState(play);
  ActuatorState b = InitialState(ideal);
  for (int i = 0; i < 2000; ++i) {
    const double u = 3.0 * std::sin(i * 0.01);
    a = Advance(play, a, u, kMid, 0.0, kDt).state;
    b = Advance(ideal, b, u, kMid, 0.0, kDt).state;
  }
  EXPECT_NEAR(a.spool, b.spool, 1e-10);
  EXPECT_NEAR(a.pressure_a_pa, b.pressure_a_pa, 1e-3);
  EXPECT_NEAR(a.pressure_b_pa, b.pressure_b_pa, 1e-3);
  // the derivative drives the spool toward the play's output too
  const ActuatorRates r = Derivative(play, a, 3.0, kMid, 0.0);
  EXPECT_NEAR(r.spool_per_s, 2.0 * M_PI * 100.0 * (0.6 - a.spool), 1e-6);
}

TEST(ValveHysteresis, RejectsAPlayOfHalfTheStrokeOrNegative) {
  ValveParams p;
  for (double w : {-0.01, 0.5, std::nan("")}) {
    p.hysteresis_fraction = w;
    EXPECT_THROW(Validate(p), InputError) << w;
  }
  p.hysteresis_fraction = 0.03;
  EXPECT_NO_THROW(Validate(p));
}

}  // namespace
}  // namespace pneumarm::pneumatics
