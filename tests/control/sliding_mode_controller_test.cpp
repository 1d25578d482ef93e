// Sliding mode on eq. 5: the linearisation inside the boundary layer has the designed
// poles, the sampled loop follows a reference without the stiffness error, and a
// start far outside the layer still reaches the surface and the reference.

#include "pneumarm/control/sliding_mode_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../support/linear_loop.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::control {
namespace {

using pneumarm::testing::ClosedLoopPoles;
using pneumarm::testing::SimulateLinearLoop;

PvaConfig LinearPlantBase() {
  PvaConfig base;
  base.dead_zone.dead_zone_estimate_v = 0.0;  // no dead zone on the linear plant
  return base;
}

TEST(SlidingModeController, LinearisationHasTheDesignPoles) {
  const SlidingModeConfig law;
  SlidingModeController smc(LinearPlantBase(), law);
  const double lambda = 5.834 / law.settling_time_s;
  EXPECT_NEAR(smc.lambda_rad_s(), lambda, 1e-12);
  EXPECT_NEAR(smc.reaching_pole_rad_s(), law.reaching_pole_ratio * lambda, 1e-12);
  const Eigen::Vector3cd poles = ClosedLoopPoles(Eq5(PlantModelParams{}, 134.0), smc.last_gains());
  std::vector<double> re;
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(poles(i).imag()), 1e-3 * lambda);  // a (numerically split) double pole
    re.push_back(poles(i).real());
  }
  std::sort(re.begin(), re.end());
  EXPECT_NEAR(re[0], -law.reaching_pole_ratio * lambda, 1e-6 * lambda);
  EXPECT_NEAR(re[1], -lambda, 1e-4 * lambda);
  EXPECT_NEAR(re[2], -lambda, 1e-4 * lambda);
}

TEST(SlidingModeController, InsideTheLayerTheErrorDecaysAsTheDoublePole) {
  // from 1 mm off (inside the layer) the error follows the continuous loop with the
  // poles {-lambda, -lambda, -r}: e(t) from RK4 on its companion form
  SlidingModeController smc(LinearPlantBase(), SlidingModeConfig{});
  const double y0 = 1e-3, duration = 3.0, period = smc.period_s();
  const Eigen::VectorXd error =
      SimulateLinearLoop(smc, 134.0, duration, Trajectory::Constant(0.0), y0);
  const double l = smc.lambda_rad_s(), r = smc.reaching_pole_rad_s();
  const double c2 = 2 * l + r, c1 = l * l + 2 * l * r, c0 = l * l * r;
  const double worst = pneumarm::testing::WorstDistanceFromContinuousLoop(
      error, y0, c0, c1, c2, period);
  // the layer's |s| < phi holds throughout, so the loop is the linear one; the backward
  // differences' delays remain
  EXPECT_LT(worst, 0.05 * y0) << worst;
  EXPECT_LT(smc.telemetry().s_m_per_s2, smc.boundary_layer_m_per_s2());
}

TEST(SlidingModeController, FollowsAQuinticWithoutTheStiffnessErrorAtEveryMass) {
  const Trajectory slow({TrajectorySegment::MinimumJerk(0.0, 10.0, 0.1, 0.3),
                         TrajectorySegment::Plateau(10.0, 14.0, 0.3)});
  for (double m : {86.5, 134.0, 180.5}) {
    SlidingModeController smc(LinearPlantBase(), SlidingModeConfig{});
    const Eigen::VectorXd e = SimulateLinearLoop(smc, m, 14.0, slow, 0.1);
    // the PVA's stiffness error on this quintic is ~1.1 mm (pva_controller_test); the
    // equivalent control's feed-forward and the switching term leave a fraction of it
    EXPECT_LT(e.cwiseAbs().maxCoeff(), 2e-4) << m;
    EXPECT_LT(std::abs(e(e.size() - 1)), 1e-5) << m;
  }
}

TEST(SlidingModeController, ReachesTheSurfaceFromFarOutsideTheLayer) {
  // 100 mm off with a 0.2 V switching term: s starts at lambda^2 * 0.1, seven times
  // phi; the switching term saturates, and the error still vanishes
  SlidingModeConfig law;
  law.switching_gain_v = 0.2;
  SlidingModeController smc(LinearPlantBase(), law);
  const Eigen::VectorXd e = SimulateLinearLoop(smc, 180.5, 6.0, Trajectory::Constant(0.0), 0.1);
  EXPECT_GT(smc.lambda_rad_s() * smc.lambda_rad_s() * 0.1, 5 * smc.boundary_layer_m_per_s2());
  EXPECT_LT(std::abs(e(e.size() - 1)), 1e-5);
}

TEST(SlidingModeController, RefusesBadSettings) {
  SlidingModeConfig law;
  law.reaching_pole_ratio = 1.0;
  EXPECT_THROW(SlidingModeController(PvaConfig{}, law), InputError);
  law = {};
  law.switching_gain_v = 0.0;
  EXPECT_THROW(SlidingModeController(PvaConfig{}, law), InputError);
  law = {};
  law.settling_time_s = -1.0;
  EXPECT_THROW(SlidingModeController(PvaConfig{}, law), InputError);
}

}  // namespace
}  // namespace pneumarm::control
