// the in-process simulation as a Plant: the real-time loop over it (unpaced) gives
// exactly the rows of experiment::RunExperiment, the reference run, and the lifecycle
// rules hold.

#include "pneumarm/io/sim_plant.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pneumarm/experiment/control_cycle.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/io/rt_loop.hpp"

namespace pneumarm::io {
namespace {

const std::string kExperiment = PNEUMARM_SOURCE_DIR "/config/experiments/variable_ppva.yaml";

TEST(SimPlant, TheLoopOverItReproducesTheReferenceRunExactly) {
  experiment::ExperimentSpec spec = experiment::LoadExperiment(kExperiment);
  spec.duration_s = 12.0;  // the first move (10-13 s) with joint 3 moving too
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  const std::vector<experiment::LogRow> reference = experiment::RunExperiment(spec, model);

  SimPlant plant(spec, model);
  ASSERT_EQ(plant.Configure(), PlantError::kOk);
  experiment::ControlCycle cycle(spec, model.steiner());
  RtLoopOptions options;
  options.period_s = spec.control_period_s;
  options.duration_s = spec.duration_s;
  options.limits.min_position_m = 0.0;
  options.limits.max_position_m = 0.45;
  options.realtime = false;
  options.paced = false;
  const RtLoopResult result = RunRtLoop(plant, cycle, options);
  ASSERT_EQ(result.reason, SafeStopReason::kCompleted) << result.detail;
  ASSERT_EQ(result.rows.size(), reference.size());
  // same code, same order of operations, same noise stream: equal up to the time
  // stamps, k * period here and MuJoCo's accumulated time there (ulps apart)
  double worst = 0.0;
  for (std::size_t k = 0; k < reference.size(); ++k) {
    const auto& a = result.rows[k];
    const auto& b = reference[k];
    const double pairs[][2] = {{a.t_s, b.t_s},
                               {a.y_d_m, b.y_d_m},
                               {a.y_m, b.y_m},
                               {a.e_m, b.e_m},
                               {a.u_v, b.u_v},
                               {a.p1_pa, b.p1_pa},
                               {a.p2_pa, b.p2_pa},
                               {a.me_steiner_kg, b.me_steiner_kg},
                               {a.me_mujoco_kg, b.me_mujoco_kg},
                               {a.q3_m, b.q3_m},
                               {a.q4_rad, b.q4_rad},
                               {a.kp_v_per_m, b.kp_v_per_m},
                               {a.kv_v_s_per_m, b.kv_v_s_per_m},
                               {a.ka_v_s2_per_m, b.ka_v_s2_per_m},
                               {a.y_true_m, b.y_true_m},
                               {a.q2_m, b.q2_m},
                               {a.q5_rad, b.q5_rad}};
    for (const auto& p : pairs) {
      worst = std::max(worst, std::fabs(p[0] - p[1]) / std::max(1.0, std::fabs(p[1])));
    }
  }
  // observed: 7.5e-11 (the ulps of time, carried through 12 s of closed loop)
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(plant.simulation().valve_command_v(), 0.0);  // deactivated: safe state
}

TEST(SimPlant, LifecycleOrderAndTheValveRange) {
  const experiment::ExperimentSpec spec = experiment::LoadExperiment(kExperiment);
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  SimPlant plant(spec, model);
  PlantSample s;
  EXPECT_EQ(plant.Activate(), PlantError::kWrongState);
  EXPECT_EQ(plant.Deactivate(), PlantError::kWrongState);
  ASSERT_EQ(plant.Configure(), PlantError::kOk);
  EXPECT_EQ(plant.Configure(), PlantError::kWrongState);
  EXPECT_EQ(plant.Read(s), PlantError::kWrongState);
  ASSERT_EQ(plant.Activate(), PlantError::kOk);
  EXPECT_EQ(plant.state(), PlantState::kActive);
  ASSERT_EQ(plant.Read(s), PlantError::kOk);
  EXPECT_EQ(plant.simulation().time_s(), 0.0);
  EXPECT_FALSE(std::isnan(s.me_mujoco_kg));
  EXPECT_EQ(plant.Write(4.0), PlantError::kOk);
  EXPECT_EQ(plant.simulation().valve_command_v(), 4.0);
  EXPECT_EQ(plant.Write(-5.2), PlantError::kCommandRejected);
  EXPECT_NE(std::string(plant.error_detail()).find("-5.2"), std::string::npos);
  EXPECT_EQ(plant.simulation().valve_command_v(), 4.0);
  ASSERT_EQ(plant.Read(s), PlantError::kOk);  // one period later
  EXPECT_NEAR(plant.simulation().time_s(), spec.control_period_s, 1e-12);
  EXPECT_EQ(plant.Deactivate(), PlantError::kOk);
  EXPECT_EQ(plant.state(), PlantState::kInactive);
  EXPECT_EQ(plant.simulation().valve_command_v(), 0.0);
}

TEST(SimPlant, ADivergingSimulationIsADeviceFaultNotACrash) {
  const experiment::ExperimentSpec spec = experiment::LoadExperiment(kExperiment);
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  SimPlant plant(spec, model);
  ASSERT_EQ(plant.Configure(), PlantError::kOk);
  ASSERT_EQ(plant.Activate(), PlantError::kOk);
  PlantSample sample;
  ASSERT_EQ(plant.Read(sample), PlantError::kOk);
  ASSERT_EQ(plant.Write(0.0), PlantError::kOk);
  // a joint-1 velocity beyond MuJoCo's mjMAXVAL: the next period's steps diverge
  plant.simulation().mj_data()->qvel[0] = 1e11;
  ::testing::internal::CaptureStderr();  // MuJoCo's own warning line
  EXPECT_EQ(plant.Read(sample), PlantError::kDeviceFault);
  ::testing::internal::GetCapturedStderr();
  EXPECT_NE(std::string(plant.error_detail()).find("the simulation diverged"), std::string::npos)
      << plant.error_detail();
  EXPECT_EQ(plant.Deactivate(), PlantError::kOk);
  EXPECT_EQ(plant.simulation().valve_command_v(), 0.0);
}

// a MuJoCo error (mju_error, thrown as sim::MujocoError) inside a lifecycle step: the
// mjData stack cut to 10 numbers, too small for one mj_forward of the arm (and 200, too
// small for the steps of a period)
TEST(SimPlant, AMujocoErrorInActivationIsADeviceFaultNotAnAbort) {
  const experiment::ExperimentSpec spec = experiment::LoadExperiment(kExperiment);
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  SimPlant plant(spec, model);
  ASSERT_EQ(plant.Configure(), PlantError::kOk);
  plant.simulation().mj_data()->nstack = 10;
  EXPECT_EQ(plant.Activate(), PlantError::kDeviceFault);
  const std::string detail = plant.error_detail();
  EXPECT_EQ(detail.rfind("activate: MuJoCo: Stack overflow", 0), 0u) << detail;
  EXPECT_EQ(plant.state(), PlantState::kInactive);
  EXPECT_EQ(plant.Deactivate(), PlantError::kOk);
  EXPECT_EQ(plant.simulation().valve_command_v(), 0.0);
}

TEST(SimPlant, AMujocoErrorInAReadIsADeviceFaultNotAnAbort) {
  const experiment::ExperimentSpec spec = experiment::LoadExperiment(kExperiment);
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  SimPlant plant(spec, model);
  ASSERT_EQ(plant.Configure(), PlantError::kOk);
  ASSERT_EQ(plant.Activate(), PlantError::kOk);
  PlantSample sample;
  ASSERT_EQ(plant.Read(sample), PlantError::kOk);
  ASSERT_EQ(plant.Write(1.0), PlantError::kOk);
  plant.simulation().mj_data()->nstack = 200;
  EXPECT_EQ(plant.Read(sample), PlantError::kDeviceFault);
  EXPECT_EQ(std::string(plant.error_detail()).rfind("read: MuJoCo: Stack overflow", 0), 0u)
      << plant.error_detail();
  EXPECT_EQ(plant.Deactivate(), PlantError::kOk);
  EXPECT_EQ(plant.simulation().valve_command_v(), 0.0);
}

}  // namespace
}  // namespace pneumarm::io
