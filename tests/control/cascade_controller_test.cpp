// The cascade on eq. 5: with the linear model's chamber pressures, the loop has the
// PVA's design poles (the pair and the force loop's k_f) and follows a reference
// without the stiffness error, at every mass it is scheduled on.

#include "pneumarm/control/cascade_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../support/linear_loop.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::control {
namespace {

using pneumarm::testing::LinearPlantBase;
using pneumarm::testing::SimulateLinearLoop;

TEST(CascadeController, GainsAreThePaperPoles) {
  CascadeController c(LinearPlantBase(), CascadeConfig{});
  const DominantPair pair = DesignDominantPair(PoleSpec{});
  EXPECT_NEAR(c.kp_per_s2(), pair.natural_frequency_rad_s * pair.natural_frequency_rad_s, 1e-9);
  EXPECT_NEAR(c.kv_per_s(), 2 * pair.damping_ratio * pair.natural_frequency_rad_s, 1e-9);
  EXPECT_NEAR(c.kf_per_s(), 10 * pair.damping_ratio * pair.natural_frequency_rad_s, 1e-9);
}

TEST(CascadeController, RegulationFollowsTheDesignedLoopAtEveryMass) {
  // from 1 mm off: the continuous loop with the desired poles (eqs. 8-10's coefficients)
  const DesiredCoefficients d = DesignCoefficients(PoleSpec{});
  for (double m : {86.5, 180.5}) {
    CascadeController c(LinearPlantBase(), CascadeConfig{});
    const double y0 = 1e-3, period = c.period_s();
    const Eigen::VectorXd error = SimulateLinearLoop(c, m, 3.0, Trajectory::Constant(0.0), y0);
    const double worst = pneumarm::testing::WorstDistanceFromContinuousLoop(
        error, y0, d.a0d, d.a1d, d.a2d, period);
    EXPECT_LT(worst, 0.05 * y0) << m << " " << worst;
  }
}

TEST(CascadeController, FollowsAQuinticWithoutTheStiffnessError) {
  const Trajectory slow({TrajectorySegment::MinimumJerk(0.0, 10.0, 0.1, 0.3),
                         TrajectorySegment::Plateau(10.0, 14.0, 0.3)});
  for (double m : {86.5, 180.5}) {
    CascadeController c(LinearPlantBase(), CascadeConfig{});
    const Eigen::VectorXd e = SimulateLinearLoop(c, m, 14.0, slow, 0.1);
    // the PVA's stiffness error here is ~1.1 mm (pva_controller_test)
    EXPECT_LT(e.cwiseAbs().maxCoeff(), 1e-4) << m;
  }
}

TEST(CascadeController, RefusesBadSettings) {
  CascadeConfig law;
  law.coulomb_friction_n = -1.0;
  EXPECT_THROW(CascadeController(PvaConfig{}, law), InputError);
  law = {};
  law.friction_velocity_band_m_per_s = 0.0;
  EXPECT_THROW(CascadeController(PvaConfig{}, law), InputError);
}

}  // namespace
}  // namespace pneumarm::control
