// Experiment files: the shipped ones load; each kind of bad input is one InputError
// naming the file and the key.

#include "pneumarm/experiment/experiment_spec.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "pneumarm/config/input_error.hpp"

namespace pneumarm::experiment {
namespace {

const std::string kDir = std::string(PNEUMARM_SOURCE_DIR) + "/config/experiments/";

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::string& text) {
  try {
    // one file per test: ctest runs the tests of this program in parallel processes
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    LoadExperiment(WriteTemp("bad_experiment_" + name + ".yaml", text));
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for:\n" << text;
  return "";
}

const std::string kValid = R"(
name: t
mass_case: "134"
duration_s: 2
controller: {type: ppva}
trajectories:
  joint1: table2
  joint3: {constant: 0.25}
  joint4: {constant: 2.817}
)";

TEST(ExperimentSpec, ShippedExperimentsLoad) {
  for (const char* f :
       {"mass_86_5_spva.yaml", "mass_134_ppva.yaml", "mass_180_5_ppva.yaml", "variable_spva.yaml",
        "variable_ppva_mujoco.yaml", "open_loop_steps.yaml"}) {
    SCOPED_TRACE(f);
    const ExperimentSpec spec = LoadExperiment(kDir + f);
    EXPECT_DOUBLE_EQ(spec.control_period_s, 1.8e-3);
    EXPECT_GT(spec.duration_s, 0.0);
  }
  const ExperimentSpec v = LoadExperiment(kDir + "variable_ppva.yaml");
  EXPECT_EQ(v.controller, ControllerKind::kPpva);
  EXPECT_EQ(v.mass_case, "variable");
  EXPECT_DOUBLE_EQ(v.joint3.Sample(30.0).position, 0.3);
  EXPECT_DOUBLE_EQ(v.joint4.Sample(30.0).position, 0.1185);
  EXPECT_DOUBLE_EQ(v.joint1.Sample(30.0).position, 0.32);
}

TEST(ExperimentSpec, ValidInlineFileLoads) {
  EXPECT_NO_THROW(LoadExperiment(WriteTemp("ok.yaml", kValid)));
}

TEST(ExperimentSpec, UnknownController) {
  const std::string msg = ErrorOf(R"(controller: {type: pid})");
  EXPECT_NE(msg.find("controller.type"), std::string::npos) << msg;
  EXPECT_NE(msg.find("spva"), std::string::npos) << msg;
}

TEST(ExperimentSpec, ControlPeriodNotPositive) {
  const std::string msg = ErrorOf("control_period_s: 0\ncontroller: {type: spva}\n");
  EXPECT_NE(msg.find("control_period_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("positive"), std::string::npos) << msg;
}

TEST(ExperimentSpec, DiscontinuousTrajectory) {
  const std::string msg = ErrorOf(R"(
controller: {type: spva}
trajectories:
  joint1:
    segments:
      - {t_begin_s: 0, t_end_s: 10, hold: 0.13}
      - {t_begin_s: 10, t_end_s: 13, from: 0.14, to: 0.225}
)");
  EXPECT_NE(msg.find("trajectories.joint1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad_experiment_"), std::string::npos) << msg;
}

TEST(ExperimentSpec, MassCaseOutsideTheModel) {
  const std::string msg = ErrorOf(R"(
mass_case: "250"
controller: {type: spva}
trajectories: {joint3: {constant: 0.3}, joint4: {constant: 0.1185}}
)");
  EXPECT_NE(msg.find("mass_case 250"), std::string::npos) << msg;
  const std::string moving =
      ErrorOf("mass_case: \"134\"\ncontroller: {type: spva}\ntrajectories: {joint3: table2}\n");
  EXPECT_NE(moving.find("held"), std::string::npos) << moving;
}

TEST(ExperimentSpec, MissingFiles) {
  EXPECT_THROW(LoadExperiment("/nonexistent/experiment.yaml"), InputError);
  const std::string msg = ErrorOf("robot: /nonexistent/robot.yaml\ncontroller: {type: spva}\n");
  EXPECT_NE(msg.find("/nonexistent/robot.yaml"), std::string::npos) << msg;
}

TEST(ExperimentSpec, UnknownKeyAndOpenLoopRange) {
  EXPECT_NE(ErrorOf("controller: {type: spva}\nduraton_s: 3\n").find("duraton_s"),
            std::string::npos);
  const std::string msg = ErrorOf(R"(
controller:
  type: open_loop
  schedule: [{t_begin_s: 0, t_end_s: 1, u_v: 7}]
)");
  EXPECT_NE(msg.find("u_v"), std::string::npos) << msg;
}

// parsed trees load as the files they stand for, and edited values are checked the same
TEST(ExperimentSpec, TreesLoadLikeTheirFiles) {
  const std::string file = kDir + "mass_134_spva.yaml";
  const std::string robot_file = std::string(PNEUMARM_SOURCE_DIR) + "/config/robot.yaml";
  const ExperimentSpec from_file = LoadExperiment(file);
  YAML::Node experiment = YAML::LoadFile(file);
  YAML::Node robot = YAML::LoadFile(robot_file);
  std::string asked;
  const auto source = [&](const std::filesystem::path& p) {
    asked = p.string();
    return robot;
  };
  const ExperimentSpec from_trees = LoadExperiment(file, experiment, source);
  EXPECT_EQ(std::filesystem::path(asked), std::filesystem::path(robot_file).lexically_normal());
  EXPECT_EQ(from_trees.name, from_file.name);
  EXPECT_EQ(from_trees.pva.nominal_mass_kg, from_file.pva.nominal_mass_kg);
  EXPECT_EQ(from_trees.pneumatics.valve.flow_gain_kg_per_s_v,
            from_file.pneumatics.valve.flow_gain_kg_per_s_v);

  experiment["controller"]["nominal_mass_kg"] = 150;
  robot["pneumatics"]["valve"]["flow_gain_kg_per_s_v"] = 5e-3;
  const ExperimentSpec edited = LoadExperiment(file, experiment, source);
  EXPECT_EQ(edited.pva.nominal_mass_kg, 150.0);
  EXPECT_EQ(edited.pneumatics.valve.flow_gain_kg_per_s_v, 5e-3);

  robot["pneumatics"]["valve"]["flow_gain_kg_per_s_v"] = -1;
  try {
    LoadExperiment(file, experiment, source);
    ADD_FAILURE() << "a negative flow gain was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.yaml: pneumatics.valve.flow_gain_kg_per_s_v"),
              std::string::npos)
        << e.what();
  }
  robot["pneumatics"]["valve"]["flow_gain_kg_per_s_v"] = 5e-3;
  experiment["controller"]["nominal_mass_gk"] = 1;
  try {
    LoadExperiment(file, experiment, source);
    ADD_FAILURE() << "an unknown key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.nominal_mass_gk: unknown key"),
              std::string::npos)
        << e.what();
  }
}

TEST(ValveSchedule, StepsAndRamps) {
  const std::vector<ValveScheduleSegment> s = {{1.0, 2.0, 1.0, 1.0}, {3.0, 5.0, 0.0, -1.0}};
  EXPECT_DOUBLE_EQ(ValveScheduleAt(s, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(ValveScheduleAt(s, 1.5), 1.0);
  EXPECT_DOUBLE_EQ(ValveScheduleAt(s, 4.0), -0.5);
  EXPECT_DOUBLE_EQ(ValveScheduleAt(s, 5.0), 0.0);
}

}  // namespace
}  // namespace pneumarm::experiment
