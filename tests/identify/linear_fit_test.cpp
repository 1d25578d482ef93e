// The output-error fit of eq. 4 on logs made by the real simulator: the ideal plant
// (linear k_q flow, no dead zone, viscous friction) with k_q and C_f perturbed at the
// three masses of the paper gives back eq. 5 at the perturbed values.

#include "pneumarm/identify/linear_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "../support/excitation_log.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/sim/linearization.hpp"

namespace pneumarm::identify {
namespace {

struct Pose {
  double mass_kg;
  double q3_m;
  double q4_rad;
};
constexpr Pose kPoses[] = {{86.5, 0.0, 2.817}, {134.0, 0.25, 2.817}, {180.5, 0.3, 0.1185}};

// a short PRBS run of the ideal plant at `pose`, k_q and C_f scaled; returns the log's
// signals (checked) and the true eq. 5 model at MuJoCo's mass and the scaled values
LogSignals SimulatedLog(const Pose& pose, double kq_factor, double cf_factor, double duration_s,
                        control::LinearModel* truth) {
  experiment::ExperimentSpec spec = pneumarm::testing::PrbsExcitation(duration_s);
  spec.joint3 = control::Trajectory::Constant(pose.q3_m);
  spec.joint4 = control::Trajectory::Constant(pose.q4_rad);
  spec.pneumatics = sim::IdealisedParams(spec.pneumatics);
  spec.pneumatics.valve.flow_gain_kg_per_s_v *= kq_factor;
  spec.pneumatics.friction.viscous_n_s_per_m *= cf_factor;
  pneumarm::testing::UseSmallPrbs(&spec);
  const std::vector<io::LogRow> rows = pneumarm::testing::RunRows(spec);
  const LogSignals s = pneumarm::testing::SignalsOf(rows, "simulated");
  *truth = control::Eq5(sim::Eq5Params(spec.pneumatics), rows.front().me_external_kg);
  EXPECT_NEAR(rows.front().me_external_kg, pose.mass_kg, 0.01 * pose.mass_kg);
  return s;
}

struct Perturbation {
  double kq;
  double cf;
};

class IdealPlant : public ::testing::TestWithParam<std::tuple<int, Perturbation>> {};

TEST_P(IdealPlant, RecoversEq5AtThePerturbedValues) {
  const Pose& pose = kPoses[std::get<0>(GetParam())];
  const Perturbation f = std::get<1>(GetParam());
  control::LinearModel truth;
  const LogSignals log = SimulatedLog(pose, f.kq, f.cf, 4.0, &truth);
  const LinearFit fit = FitLinearModel(log);
  SCOPED_TRACE(::testing::Message() << "m_E " << pose.mass_kg << " kg, k_q x" << f.kq
                                    << ", C_f x" << f.cf << ": b0 " << fit.model.b0 << " / "
                                    << truth.b0 << ", a1 " << fit.model.a1 << " / " << truth.a1
                                    << ", a2 " << fit.model.a2 << " / " << truth.a2);
  // the round-trip table of docs/identify.md
  std::printf("| %.1f | %.1f | %.1f | %.2f / %.2f | %.2f / %.2f | %.3f / %.3f | %.4f |\n",
              pose.mass_kg, f.kq, f.cf, fit.model.b0, truth.b0, fit.model.a1, truth.a1,
              fit.model.a2, truth.a2, fit.nrmse_validation);
  EXPECT_NEAR(fit.model.b0 / truth.b0, 1.0, 0.05);
  EXPECT_NEAR(fit.model.a1 / truth.a1, 1.0, 0.05);
  EXPECT_NEAR(fit.model.a2 / truth.a2, 1.0, 0.05);
  // the simulator applies each command at its sample: no delay beyond the hold
  EXPECT_EQ(fit.input_delay_periods, 0);
  // the held-out part is predicted by the model alone, from the start of the log
  EXPECT_LT(fit.nrmse_validation, 0.1);
  // the standard errors are small but not zero
  EXPECT_GT(fit.std_error.a1, 0.0);
  EXPECT_LT(fit.std_error.a1, 0.05 * fit.model.a1);
}

INSTANTIATE_TEST_SUITE_P(
    MassesAndPerturbations, IdealPlant,
    ::testing::Combine(::testing::Values(0, 1, 2),
                       ::testing::Values(Perturbation{0.7, 0.7}, Perturbation{0.7, 1.5},
                                         Perturbation{1.5, 0.7}, Perturbation{1.5, 1.5})));

TEST(LinearFit, SimulationOfAKnownModelIsFitExactly) {
  // noise-free y from the fit's own simulation: the fit lands on the model it came from
  const control::LinearModel model{52.3, 28.7, 1.99};
  const LogSignals log =
      pneumarm::testing::LinearModelLog("synthetic", model, 2000, {20, 60, 0.1, -0.05});
  const LinearFit fit = FitLinearModel(log);
  EXPECT_NEAR(fit.model.b0, model.b0, 1e-4 * model.b0);
  EXPECT_NEAR(fit.model.a1, model.a1, 1e-4 * model.a1);
  EXPECT_NEAR(fit.model.a2, model.a2, 1e-3 * model.a2);
  EXPECT_NEAR(fit.input_offset_v, 0.0, 1e-5);
  EXPECT_LT(fit.nrmse_validation, 1e-4);
}

TEST(LinearFit, AnInputDelayIsFound) {
  const control::LinearModel model{52.3, 28.7, 1.99};
  const LogSignals log =
      pneumarm::testing::LinearModelLog("delayed", model, 2000, {20, 60, 0.1, -0.05}, 3);
  const LinearFit fit = FitLinearModel(log);
  EXPECT_EQ(fit.input_delay_periods, 3);
  EXPECT_NEAR(fit.model.a1, model.a1, 1e-4 * model.a1);
  EXPECT_NEAR(fit.model.b0, model.b0, 1e-4 * model.b0);
  EXPECT_LT(fit.nrmse_validation, 1e-4);
}

TEST(LinearFit, ImpliedParametersInvertEq5) {
  control::PlantModelParams p;
  p.flow_gain_kg_per_s_v *= 1.3;
  p.viscous_friction_n_s_per_m *= 0.8;
  const ImpliedParameters implied = ImpliedByEq5(p, control::Eq5(p, 150.0));
  EXPECT_NEAR(implied.mass_kg, 150.0, 1e-9);
  EXPECT_NEAR(implied.flow_gain_kg_per_s_v, p.flow_gain_kg_per_s_v, 1e-12);
  EXPECT_NEAR(implied.viscous_n_s_per_m, p.viscous_friction_n_s_per_m, 1e-9);
}

TEST(LinearFit, RefusesALogWithoutRoomForValidation) {
  LogSignals log;
  log.file = "tiny";
  log.period_s = 0.01;
  for (int k = 0; k < 220; ++k) {
    log.t_s.push_back(k * 0.01);
    log.u_v.push_back(k % 10 < 5 ? 0.1 : -0.1);
    log.y_m.push_back(0.2);
  }
  EXPECT_THROW(FitLinearModel(log), InputError);
}

TEST(LinearFit, NrmseIsZeroForAPerfectModelAndOneForTheMean) {
  const std::vector<double> y = {1.0, 2.0, 3.0, 4.0};
  EXPECT_DOUBLE_EQ(Nrmse(y, y, 0, 4), 0.0);
  EXPECT_DOUBLE_EQ(Nrmse(y, std::vector<double>(4, 2.5), 0, 4), 1.0);
}

}  // namespace
}  // namespace pneumarm::identify
