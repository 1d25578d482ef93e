// the in-process simulation as a Plant: the one loop over it (unpaced, what `run` does)
// gives exactly the rows of a loop written directly against the Simulation (sample,
// control cycle, zero-order hold), the side channel carries the true state, and the
// lifecycle rules hold.

#include "pneumarm/sim/sim_plant.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

#include "../support/files.hpp"

#include "pneumarm/control/control_cycle.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/io/hw/deploy.hpp"
#include "pneumarm/io/hw/rt_loop.hpp"
#include "pneumarm/pneumatics/cylinder.hpp"
#include "pneumarm/sim/mujoco_messages.hpp"

namespace pneumarm::sim {
namespace {

using io::PlantError;
using io::PlantReading;
using io::PlantState;

const std::string kExperiment = PNEUMARM_SOURCE_DIR "/config/experiments/variable_ppva.yaml";

TEST(SimPlant, TheLoopOverItReproducesTheReferenceRunExactly) {
  experiment::ExperimentSpec spec = experiment::LoadExperiment(kExperiment);
  spec.duration_s = 12.0;  // the first move (10-13 s) with joint 3 moving too
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  // the reference: the loop written out against the Simulation itself
  std::vector<io::LogRow> reference;
  {
    Simulation direct(model, spec.sensors, spec.seed);
    direct.Reset(spec.joint1.Sample(0.0).position, experiment::ServoTargetsAt(spec, 0.0));
    control::ControlCycle cycle(experiment::CycleSpecOf(spec), model.steiner());
    const long periods = std::lround(spec.duration_s / spec.control_period_s);
    for (long k = 0; k <= periods; ++k) {
      const double t_s = k * spec.control_period_s;
      direct.AdvanceTo(t_s);
      control::Sample m = direct.Measure();
      m.t_s = t_s;
      control::Telemetry telemetry;
      const double u_v = cycle.Step(m, telemetry);
      const auto q = direct.joint_positions();
      reference.push_back(io::MakeLogRow(telemetry, {direct.piston_position_m(), q[1], q[4]}));
      direct.SetValveCommand(u_v);
      direct.SetServoTargets(experiment::ServoTargetsAt(spec, t_s));
    }
  }

  const std::vector<io::LogRow> rows = experiment::RunExperiment(spec, model);
  ASSERT_EQ(rows.size(), reference.size());
  // same code, same order of operations, same noise stream: equal to the last bit
  double worst = 0.0;
  for (std::size_t k = 0; k < reference.size(); ++k) {
    const auto& a = rows[k];
    const auto& b = reference[k];
    const double pairs[][2] = {{a.t_s, b.t_s},
                               {a.y_d_m, b.y_d_m},
                               {a.y_m, b.y_m},
                               {a.e_m, b.e_m},
                               {a.u_v, b.u_v},
                               {a.p1_pa, b.p1_pa},
                               {a.p2_pa, b.p2_pa},
                               {a.me_steiner_kg, b.me_steiner_kg},
                               {a.me_external_kg, b.me_external_kg},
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
  EXPECT_EQ(worst, 0.0);
}

TEST(SimPlant, LifecycleOrderAndTheValveRange) {
  const experiment::ExperimentSpec spec = experiment::LoadExperiment(kExperiment);
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  SimPlant plant(model, experiment::SimPlantConfigOf(spec));
  PlantReading s;
  EXPECT_EQ(plant.Activate(), PlantError::kWrongState);
  EXPECT_EQ(plant.Deactivate(), PlantError::kWrongState);
  ASSERT_EQ(plant.Configure(), PlantError::kOk);
  EXPECT_EQ(plant.Configure(), PlantError::kWrongState);
  EXPECT_EQ(plant.Read(s), PlantError::kWrongState);
  ASSERT_EQ(plant.Activate(), PlantError::kOk);
  EXPECT_EQ(plant.state(), PlantState::kActive);
  ASSERT_EQ(plant.Read(s), PlantError::kOk);
  EXPECT_EQ(plant.simulation().time_s(), 0.0);
  // MuJoCo's equivalent mass comes as the sample's external mass; the true state by
  // the side channel
  EXPECT_EQ(s.sample.external_mass_kg, plant.simulation().equivalent_mass_mujoco_kg());
  EXPECT_EQ(plant.truth().y_true_m, plant.simulation().piston_position_m());
  EXPECT_EQ(plant.truth().q2_m, plant.simulation().joint_positions()[1]);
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

// the experiment's simulated plant, configured and active; Start(u) reads one period and
// writes u
class ActiveSimPlant : public ::testing::Test {
 protected:
  void Start(double valve_v) {
    ASSERT_EQ(plant.Configure(), PlantError::kOk);
    ASSERT_EQ(plant.Activate(), PlantError::kOk);
    ASSERT_EQ(plant.Read(sample), PlantError::kOk);
    ASSERT_EQ(plant.Write(valve_v), PlantError::kOk);
  }

  const experiment::ExperimentSpec spec = experiment::LoadExperiment(kExperiment);
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  SimPlant plant{model, experiment::SimPlantConfigOf(spec)};
  PlantReading sample;
};

TEST_F(ActiveSimPlant, ADivergingSimulationIsADeviceFaultNotACrash) {
  ASSERT_NO_FATAL_FAILURE(Start(0.0));
  // a joint-1 velocity beyond MuJoCo's mjMAXVAL: the next period's steps diverge
  plant.simulation().mj_data()->qvel[0] = 1e11;
  ::testing::internal::CaptureStderr();  // MuJoCo's own warning line
  EXPECT_EQ(plant.Read(sample), PlantError::kDeviceFault);
  ::testing::internal::GetCapturedStderr();
  EXPECT_NE(std::string(plant.error_detail()).find("the simulation diverged"), std::string::npos)
      << plant.error_detail();
  EXPECT_EQ(plant.Deactivate(), PlantError::kOk);
  EXPECT_EQ(plant.simulation().valve_command_v(), 0.0);
  // the cause is kept for a caller that wants the exception itself (run: exit 2)
  EXPECT_THROW(plant.RethrowFailure(), UnstableSimulation);
}

TEST(SimPlant, ARunThatStopsRethrowsWhatStoppedIt) {
  experiment::ExperimentSpec spec = experiment::LoadExperiment(kExperiment);
  spec.duration_s = 0.1;
  spec.pneumatics.friction.viscous_n_s_per_m = 1e7;  // diverges within milliseconds
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  ::testing::internal::CaptureStderr();
  EXPECT_THROW(experiment::RunExperiment(spec, model), UnstableSimulation);
  ::testing::internal::GetCapturedStderr();
}

// a MuJoCo error (mju_error, thrown as sim::MujocoError) inside a lifecycle step: the
// mjData stack cut to 10 numbers, too small for one mj_forward or mj_step of the arm (200
// was too small for the two steps of a period at 0.9 ms, not for the one at 1.8 ms)
TEST(SimPlant, AMujocoErrorInActivationIsADeviceFaultNotAnAbort) {
  const experiment::ExperimentSpec spec = experiment::LoadExperiment(kExperiment);
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  SimPlant plant(model, experiment::SimPlantConfigOf(spec));
  ASSERT_EQ(plant.Configure(), PlantError::kOk);
  plant.simulation().mj_data()->nstack = 10;
  EXPECT_EQ(plant.Activate(), PlantError::kDeviceFault);
  const std::string detail = plant.error_detail();
  EXPECT_EQ(detail.rfind("activate: MuJoCo: Stack overflow", 0), 0u) << detail;
  // naming the model file and the real reason
  EXPECT_NE(detail.find("(model " + model.file().string() + ", the step after t = "),
            std::string::npos)
      << detail;
  EXPECT_NE(detail.find("scratch stack of 10 numbers (the model's <size nstack>)"),
            std::string::npos)
      << detail;
  EXPECT_EQ(plant.state(), PlantState::kInactive);
  EXPECT_EQ(plant.Deactivate(), PlantError::kOk);
  EXPECT_EQ(plant.simulation().valve_command_v(), 0.0);
}

TEST_F(ActiveSimPlant, AMujocoErrorInAReadIsADeviceFaultNotAnAbort) {
  ASSERT_NO_FATAL_FAILURE(Start(1.0));
  plant.simulation().mj_data()->nstack = 10;
  EXPECT_EQ(plant.Read(sample), PlantError::kDeviceFault);
  EXPECT_EQ(std::string(plant.error_detail()).rfind("read: MuJoCo: Stack overflow", 0), 0u)
      << plant.error_detail();
  EXPECT_EQ(plant.Deactivate(), PlantError::kOk);
  EXPECT_EQ(plant.simulation().valve_command_v(), 0.0);
}


// deploy's soft limits against the hard end stops: an open-loop +5 V stroke from
// mid-stroke on the simulated plant, with the loop's limits as deploy sets them (5 mm
// inside the stroke) and without them
std::vector<io::LogRow> StrokeIntoTheStop(bool soft_limits, io::SafeStopReason* reason) {
  const auto dir = testing::FreshTempDir("sim-plant-stroke");
  const auto file = dir / "stroke.yaml";
  std::ofstream(file) << R"(name: stroke
mass_case: "134"
duration_s: 2
control_period_s: 0.0018
physics_timestep_s: 0.0018
physics_coupling: position
seed: 1
controller:
  type: open_loop
  schedule:
    - {t_begin_s: 0.1, t_end_s: 2.0, u_v: 5.0}
trajectories:
  joint1: {constant: 0.225}
  joint3: {constant: 0.25}
  joint4: {constant: 2.817}
)";
  const experiment::ExperimentSpec spec = experiment::LoadExperiment(file);
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  SimPlant plant(model, experiment::SimPlantConfigOf(spec));
  control::ControlCycle cycle(experiment::CycleSpecOf(spec), model.steiner());
  io::DeploySetup setup;
  setup.cycle = experiment::CycleSpecOf(spec);
  setup.control_period_s = spec.control_period_s;
  setup.duration_s = spec.duration_s;
  setup.stroke_m = pneumatics::Stroke_m(model.pneumatics().cylinder);
  io::DeployOptions options;
  options.realtime = false;
  options.paced = false;
  io::RtLoopOptions loop = io::DeployLoopOptions(setup, options);
  loop.stop_on_signal = false;
  loop.truth = [&plant] { return plant.truth(); };
  if (!soft_limits) loop.limits = io::SafetyLimits{};
  EXPECT_EQ(plant.Configure(), PlantError::kOk);
  const io::RtLoopResult r = io::RunRtLoop(plant, cycle, loop);
  *reason = r.reason;
  EXPECT_TRUE(r.reason == io::SafeStopReason::kCompleted ||
              r.reason == io::SafeStopReason::kSoftLimit)
      << r.detail;
  return r.rows;
}

TEST(SimPlant, DeploysSoftLimitsStopTheLoopBeforeTheHardStop) {
  const double stroke_m = pneumatics::Stroke_m(pneumatics::CylinderParams{});
  const double upper_stop_m = 0.5 * stroke_m + 0.225;  // joint 1's range, 2.25 rad x R_p
  io::SafeStopReason reason = io::SafeStopReason::kCompleted;
  const std::vector<io::LogRow> limited = StrokeIntoTheStop(true, &reason);
  EXPECT_EQ(reason, io::SafeStopReason::kSoftLimit);
  ASSERT_FALSE(limited.empty());
  // the loop stopped in the period its sample left the 5 mm margin (that period is not
  // logged: the last row is one period before, within a period's travel, 3 mm at
  // 1.5 m/s), the piston not yet on the cap
  EXPECT_GT(limited.back().y_m, stroke_m - 0.005 - 0.003);
  EXPECT_LT(limited.back().y_true_m, upper_stop_m - 0.004);
  for (const io::LogRow& row : limited) EXPECT_LE(row.y_m, stroke_m - 0.005);
  // without them the piston reaches the cap and rests on it, never past it by more than
  // the stop's compliance, and the sensor reads where it is
  const std::vector<io::LogRow> free = StrokeIntoTheStop(false, &reason);
  EXPECT_EQ(reason, io::SafeStopReason::kCompleted);
  double y_max = 0.0;
  for (const io::LogRow& row : free) y_max = std::max(y_max, row.y_true_m);
  EXPECT_GT(y_max, upper_stop_m - 1e-5);
  EXPECT_LT(y_max, upper_stop_m + 1e-5);
  EXPECT_NEAR(free.back().y_true_m, upper_stop_m, 1e-5);
  EXPECT_NEAR(free.back().y_m, free.back().y_true_m, 2e-5);  // 5 um steps, 2 um noise
}

}  // namespace
}  // namespace pneumarm::sim
