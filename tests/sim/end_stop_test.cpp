// The hard end stops on a bare slide (no pneumatics): MuJoCo's pipeline stage by stage
// with HoldEndStops between its reference accelerations and its constraint solver, as
// the pneumatic actuator's mjcb_control runs it, against MuJoCo's own soft limit.

#include "pneumarm/sim/end_stop.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "../support/inline_mjcf.hpp"

namespace pneumarm::sim {
namespace {

constexpr double kMass_kg = 100.0;
constexpr double kDt_s = 1.8e-3;  // the Table 3 runs' physics step
constexpr double kRange_m = 0.2;  // the slide's stops at +-0.2 m

using ModelPtr = pneumarm::testing::MjModelPtr;
using DataPtr = pneumarm::testing::MjDataPtr;

// a 100 kg slide with stops at +-0.2 m, driven by a motor of 1 N per unit of ctrl
ModelPtr Slide() {
  const std::string xml = R"(<mujoco>
  <option timestep="0.0018" integrator="Euler" gravity="0 0 0"/>
  <worldbody>
    <body>
      <joint name="slide" type="slide" axis="1 0 0" limited="true" range="-0.2 0.2"/>
      <geom type="box" size="0.05 0.05 0.05" mass="100" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator><motor joint="slide" gear="1" ctrllimited="false"/></actuator>
</mujoco>)";
  return pneumarm::testing::CompileInlineMjcf(xml, "slide.xml");
}

// one semi-implicit Euler step with the stops held (the stages of mj_forward, with
// HoldEndStops where mjcb_control runs)
void StepWithStops(const mjModel* m, mjData* d) {
  mj_fwdPosition(m, d);
  mj_fwdVelocity(m, d);
  HoldEndStops(m, d, 0);
  mj_fwdActuation(m, d);
  mj_fwdAcceleration(m, d);
  mj_fwdConstraint(m, d);
  mj_Euler(m, d);
}

struct Impact {
  double overrun_m = 0.0;        // furthest past the stop
  double absorbed_j = 0.0;       // the stop's work against the motion, F (v + v') / 2 dt
  double balance_error_j = 0.0;  // worst per-step |dKE - (F + F_stop) (v + v') / 2 dt|
  double end_position_m = 0.0;
  double end_velocity_m_per_s = 0.0;
};

// the slide launched from 0.1 m at v0 toward the upper stop, pushed by `force_n` for 0.5 s
Impact Launch(bool held, double v0_m_per_s, double force_n) {
  ModelPtr m = Slide();
  if (held) ConfigureEndStops(m.get(), 0, 1.0);
  DataPtr d(mj_makeData(m.get()));
  d->qpos[0] = 0.1;
  d->qvel[0] = v0_m_per_s;
  d->ctrl[0] = force_n;
  Impact out;
  for (int i = 0; i < static_cast<int>(0.5 / kDt_s); ++i) {
    const double v = d->qvel[0];
    if (held) {
      StepWithStops(m.get(), d.get());
    } else {
      mj_step(m.get(), d.get());
    }
    const double v1 = d->qvel[0];
    const double mean = 0.5 * (v + v1);
    const double stop_n = EndStopForce_n(m.get(), d.get(), 0, 1.0);
    const double kinetic = 0.5 * kMass_kg * (v1 * v1 - v * v);
    if (held) {
      out.absorbed_j -= stop_n * mean * kDt_s;
      out.balance_error_j = std::max(
          out.balance_error_j, std::fabs(kinetic - (force_n + stop_n) * mean * kDt_s));
    }
    out.overrun_m = std::max(out.overrun_m, d->qpos[0] - kRange_m);
  }
  out.end_position_m = d->qpos[0];
  out.end_velocity_m_per_s = d->qvel[0];
  return out;
}

TEST(EndStop, StopsThePistonOnTheCapWithinTheStopsCompliance) {
  // 1.5 m/s into the stop, pushed on with 200 N: one step's travel is 2.7 mm
  const Impact held = Launch(true, 1.5, 200.0);
  const double step_travel_m = 1.5 * kDt_s;
  EXPECT_LT(held.overrun_m, (1.0 - kEndStopImpedance) * step_travel_m * 1.05);
  // at rest on the cap, pressed by 200 N: (1 - d) / d F dt^2 / m past it
  EXPECT_NEAR(held.end_position_m, kRange_m, 1e-6);
  EXPECT_NEAR(held.end_velocity_m_per_s, 0.0, 1e-6);
  // MuJoCo's own limit (solref 0.02 s) lets the same slide far past the cap
  const Impact soft = Launch(false, 1.5, 200.0);
  EXPECT_GT(soft.overrun_m, 5e-3);
}

TEST(EndStop, TheImpactsEnergyIsTheKineticEnergyTheStopTakes) {
  const Impact held = Launch(true, 1.5, 200.0);
  // per step the kinetic energy changes by the work of the motor and the stop over the
  // step's mean velocity (semi-implicit Euler on a constant mass), to rounding
  EXPECT_LT(held.balance_error_j, 1e-9);
  // the stop takes the whole 112.5 J of the launch plus what the motor did on the way,
  // 200 N over the 0.1 m to the cap, in the same measure (the force times the step's
  // mean velocity, which adds F dt (v0 - v_end) / 2 to F dx); the slide ends at rest
  const double motor_j = 200.0 * (0.1 + 0.5 * kDt_s * 1.5);
  EXPECT_NEAR(held.absorbed_j, 0.5 * kMass_kg * 1.5 * 1.5 + motor_j, 0.01);
}

TEST(EndStop, LeavesTheMotionAloneAwayFromTheStops) {
  // within the reach of the stop rows but not crossing in the step: no force, the
  // free motion exactly
  ModelPtr m = Slide();
  ConfigureEndStops(m.get(), 0, 1.0);
  DataPtr held(mj_makeData(m.get()));
  DataPtr free(mj_makeData(m.get()));
  for (mjData* d : {held.get(), free.get()}) {
    d->qpos[0] = 0.17;  // 30 mm from the stop, inside its 50 mm reach
    d->qvel[0] = 0.5;
    d->ctrl[0] = -100.0;
  }
  for (int i = 0; i < 20; ++i) {
    StepWithStops(m.get(), held.get());
    EXPECT_GT(held->nefc, 0);
    EXPECT_EQ(EndStopForce_n(m.get(), held.get(), 0, 1.0), 0.0);
    free->qvel[0] += kDt_s * free->ctrl[0] / kMass_kg;
    free->qpos[0] += kDt_s * free->qvel[0];
    EXPECT_NEAR(held->qpos[0], free->qpos[0], 1e-12);
  }
}

}  // namespace
}  // namespace pneumarm::sim
