// Experiment files: the shipped ones load; each kind of bad input is one InputError
// naming the file and the key.

#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/io/hw/run_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "pneumarm/input_error.hpp"
#include "../support/files.hpp"
#include "pneumarm/spec/field_paths.hpp"
#include "pneumarm/spec/robot_profile.hpp"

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
        "variable_ppva_mujoco.yaml", "open_loop_steps.yaml", "excitation_prbs_134.yaml",
        "excitation_steps_134.yaml"}) {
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
  const std::string msg = ErrorOf(R"(controller: {type: fuzzy})");
  EXPECT_NE(msg.find("controller.type"), std::string::npos) << msg;
  EXPECT_NE(msg.find("spva"), std::string::npos) << msg;
}

TEST(ExperimentSpec, ALawsSettingOutOfItsRangeNamesItsKey) {
  const std::string msg =
      ErrorOf("controller: {type: sliding_mode, sliding_mode: {reaching_pole_ratio: 100}}\n");
  EXPECT_NE(msg.find("controller.sliding_mode.reaching_pole_ratio"), std::string::npos) << msg;
  // and a PID whose frequency needs a negative kd is refused by the law, before any run
  const std::string pid =
      ErrorOf("controller: {type: pid, pid: {natural_frequency_rad_s: 2}}\n");
  EXPECT_NE(pid.find("negative derivative gain"), std::string::npos) << pid;
}

TEST(ExperimentSpec, ALawsSectionUnderAnotherLawIsRefused) {
  const std::string msg =
      ErrorOf("controller: {type: ppva, pid: {natural_frequency_rad_s: 6}}\n");
  EXPECT_NE(msg.find("controller.pid"), std::string::npos) << msg;
  EXPECT_NE(msg.find("controller.pid.natural_frequency_rad_s: set to 6, but it is read only "
                     "when controller.type is pid"),
            std::string::npos)
      << msg;
  const std::string ff = ErrorOf("controller: {type: spva, pva_ff: {gains: fixed}}\n");
  EXPECT_NE(ff.find("controller.pva_ff"), std::string::npos) << ff;
}

TEST(ExperimentSpec, ControlPeriodNotPositive) {
  const std::string msg = ErrorOf("control_period_s: 0\ncontroller: {type: spva}\n");
  EXPECT_NE(msg.find("control_period_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[1e-04, 0.1] s"), std::string::npos) << msg;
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

// every message names the key; `words` must all be in it
void ExpectRefused(const std::string& text, std::initializer_list<const char*> words) {
  const std::string msg = ErrorOf(text);
  for (const char* w : words) EXPECT_NE(msg.find(w), std::string::npos) << msg << " lacks " << w;
}

TEST(ExperimentSpec, PhysicsTimestepMustDivideTheControlPeriod) {
  const std::string c = "controller: {type: spva}\n";
  // 1e-300 s would take 1e297 steps per period: it ran forever
  ExpectRefused(c + "physics_timestep_s: 1e-300\n",
                {"physics_timestep_s", "[1e-07, 0.1] s", "at most 10000 steps", "line 2"});
  ExpectRefused(c + "physics_timestep_s: 1e-7\n",
                {"physics_timestep_s", "at most 10000 physics steps per control period"});
  ExpectRefused(c + "physics_timestep_s: 0.0007\n",
                {"physics_timestep_s", "must divide control_period_s", "2.57143"});
  ExpectRefused(c + "physics_timestep_s: 0.0036\n",
                {"physics_timestep_s", "must not exceed control_period_s"});
  // 0.0018 / 0.0009 and the shipped 0.0018 / 0.00045 (4.000000000000001) are whole
  EXPECT_NO_THROW(LoadExperiment(WriteTemp("ts_ok.yaml", kValid + "physics_timestep_s: 0.0009\n")));
}

TEST(ExperimentSpec, PhysicsCouplingIsAnExperimentsChoiceThatAProfileKeeps) {
  using pneumatics::PistonCoupling;
  EXPECT_EQ(LoadExperiment(WriteTemp("coupling_default.yaml", kValid)).pneumatics.coupling,
            PistonCoupling::kStartVelocity);
  ExperimentSpec spec =
      LoadExperiment(WriteTemp("coupling_position.yaml", kValid + "physics_coupling: position\n"));
  EXPECT_EQ(spec.pneumatics.coupling, PistonCoupling::kPosition);
  // the coupling belongs to the run's numerics, not to the robot: a profile keeps it
  ApplyRobotProfile(std::string(PNEUMARM_SOURCE_DIR) + "/config/robot_rig.yaml", &spec);
  EXPECT_EQ(spec.pneumatics.coupling, PistonCoupling::kPosition);
  ExpectRefused(kValid + "physics_coupling: implicit\n",
                {"physics_coupling", "start_velocity", "position", "implicit"});
}

TEST(ExperimentSpec, DurationIsBoundedByOnePeriodAndTheLogsMemory) {
  const std::string c = "controller: {type: spva}\n";
  // 1e9 s was a std::bad_alloc ("internal error"), 1e308 a vector::reserve error
  for (const char* d : {"3200", "86400"}) {
    ExpectRefused(c + "duration_s: " + d + "\n",
                  {"duration_s", "longer than 3178.84 s (53.0 min)", "256 MiB", "152 bytes"});
  }
  for (const char* d : {"1e9", "1e308"}) {
    ExpectRefused(c + "duration_s: " + d + "\n", {"duration_s", "[0, 86400] s", "line 2"});
  }
  ExpectRefused(c + "duration_s: 1e-9\n", {"duration_s", "shorter than one control period"});
  EXPECT_NEAR(io::MaxLogDuration_s(1.8e-3), 3178.84, 0.01);
  EXPECT_EQ(io::LogDurationProblem(3178.0, 1.8e-3), "");
  EXPECT_NE(io::LogDurationProblem(std::nan(""), 1.8e-3), "");
}

TEST(ExperimentSpec, TrajectoriesStayWithinTheJointRangesOfTheModel) {
  const std::string c = "controller: {type: spva}\n";
  // joint3 is the vertical slide, [-0.01, 0.31] m in mjcf/cylindrical_arm.xml
  ExpectRefused(c + "trajectories: {joint3: {constant: 100}}\n",
                {"trajectories.joint3", "reaches 100 m", "[-0.01, 0.31] m", "scene.xml"});
  ExpectRefused(c +
                    "trajectories:\n  joint4:\n    segments:\n"
                    "      - {t_begin_s: 0, t_end_s: 1, from: 0, to: 9}\n",
                {"trajectories.joint4", "rad", "outside the range"});
  // joint 1's reference is the piston position, within the 0.45 m stroke
  ExpectRefused(c + "trajectories: {joint1: {constant: 0.5}}\n",
                {"trajectories.joint1", "0.5 m", "stroke"});
}

TEST(ExperimentSpec, ACylinderWhoseStrokeIsNotTheModelsIsTheRobotFilesError) {
  // half the area doubles the stroke swept_volume_m3 / area_m2: the message names the
  // robot file and its keys, and the model's 0.45 m (it blamed mjcf/scene.xml, joint 1's
  // range in piston positions of that stroke)
  spec::RobotProfile robot =
      spec::ReadRobotProfile(std::string(PNEUMARM_SOURCE_DIR) + "/config/robot.yaml");
  robot.pneumatics.cylinder.area_m2 = 4.02e-4;
  const std::string file = WriteTemp("robot_area_half.yaml", spec::WriteRobotProfile(robot, {}));
  const std::string message = ErrorOf("robot: " + file + kValid);
  EXPECT_NE(message.find("robot_area_half.yaml: pneumatics.cylinder.area_m2 (0.000402 m^2)"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("but joint 1 of "), std::string::npos) << message;
  EXPECT_NE(message.find("allows 0.45 m of piston travel"), std::string::npos) << message;
}

TEST(ExperimentSpec, DuplicateKeysAreRefusedNotFirstWins) {
  ExpectRefused(kValid + "duration_s: 3\n", {"duration_s", "key given twice", "first on line 4"});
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

TEST(Prbs, SeededBitsOfTheAmplitudeAroundTheOffset) {
  PrbsExcitation p;
  p.t_begin_s = 1.0;
  p.t_end_s = 3.01;
  p.amplitude_v = 0.5;
  p.offset_v = 0.1;
  p.bit_period_s = 0.02;
  p.seed = 7;
  const std::vector<ValveScheduleSegment> a = PrbsSegments(p);
  ASSERT_EQ(a.size(), 101u);  // 100 whole bits and a cut one
  EXPECT_DOUBLE_EQ(a.front().t_begin_s, 1.0);
  EXPECT_DOUBLE_EQ(a.back().t_end_s, 3.01);
  int high = 0;
  for (const ValveScheduleSegment& s : a) {
    EXPECT_EQ(s.u_begin_v, s.u_end_v);
    EXPECT_TRUE(std::abs(s.u_begin_v - 0.6) < 1e-12 || std::abs(s.u_begin_v + 0.4) < 1e-12);
    high += s.u_begin_v > 0.1;
  }
  // both levels appear about equally often; the same seed gives the same bits
  EXPECT_GT(high, 30);
  EXPECT_LT(high, 71);
  const std::vector<ValveScheduleSegment> again = PrbsSegments(p);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].u_begin_v, again[i].u_begin_v);
  p.seed = 8;
  int differ = 0;
  const std::vector<ValveScheduleSegment> other = PrbsSegments(p);
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i].u_begin_v != other[i].u_begin_v;
  EXPECT_GT(differ, 20);
}

TEST(Prbs, DoubletsCancelPairByPair) {
  PrbsExcitation p;
  p.t_end_s = 2.0;
  p.amplitude_v = 1.0;
  p.bit_period_s = 0.05;
  p.doublet = true;
  const std::vector<ValveScheduleSegment> a = PrbsSegments(p);
  ASSERT_EQ(a.size(), 40u);
  for (std::size_t i = 0; i + 1 < a.size(); i += 2) {
    EXPECT_EQ(a[i].u_begin_v, -a[i + 1].u_begin_v) << i;
  }
}

TEST(ExperimentSpec, PrbsScheduleLoadsAndIsChecked) {
  const ExperimentSpec spec = LoadExperiment(kDir + "excitation_prbs_134.yaml");
  EXPECT_EQ(spec.controller, ControllerKind::kOpenLoop);
  EXPECT_DOUBLE_EQ(spec.position_hold_gain_v_per_m, 0.5);
  ASSERT_GT(spec.valve_schedule.size(), 700u);
  EXPECT_DOUBLE_EQ(std::abs(ValveScheduleAt(spec.valve_schedule, 10.0)), 0.6);
  const std::string over = ErrorOf(R"(
controller:
  type: open_loop
  schedule: [{t_begin_s: 0, t_end_s: 1, prbs: {amplitude_v: 4, offset_v: 2, bit_period_s: 0.05}}]
)");
  EXPECT_NE(over.find("amplitude_v"), std::string::npos) << over;
  const std::string fast = ErrorOf(R"(
controller:
  type: open_loop
  schedule: [{t_begin_s: 0, t_end_s: 1, prbs: {amplitude_v: 1, bit_period_s: 0.001}}]
)");
  EXPECT_NE(fast.find("bit_period_s"), std::string::npos) << fast;
  const std::string gain = ErrorOf(R"(
controller:
  type: open_loop
  position_hold_gain_v_per_m: -1
  schedule: [{t_begin_s: 0, t_end_s: 1, u_v: 1}]
)");
  EXPECT_NE(gain.find("position_hold_gain_v_per_m"), std::string::npos) << gain;
}

}  // namespace
}  // namespace pneumarm::experiment

namespace pneumarm::experiment {
namespace {

// the robot profile's controller_design reaches the controller's eq. 5 and dead-zone
// inverse; without it the design stays on Table 1 whatever the plant is
TEST(ControllerDesign, TheProfileSectionSetsThePvaDesignModel) {
  const std::string base = std::string(PNEUMARM_SOURCE_DIR) + "/config/robot.yaml";
  std::ifstream in(base);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string robot =
      WriteTemp("robot_with_design.yaml",
                text +
                    "controller_design:\n  flow_gain_kg_per_s_v: 2.5e-3\n  viscous_n_s_per_m: 400\n"
                    "  dead_zone_estimate_v: 0.27\n");
  const ExperimentSpec plain = LoadExperiment(kDir + "mass_134_ppva.yaml");
  ExperimentSpec designed = plain;
  ApplyRobotProfile(robot, &designed);
  EXPECT_DOUBLE_EQ(designed.pva.plant.flow_gain_kg_per_s_v, 2.5e-3);
  EXPECT_DOUBLE_EQ(designed.pva.plant.viscous_friction_n_s_per_m, 400.0);
  EXPECT_DOUBLE_EQ(designed.pva.dead_zone.dead_zone_estimate_v, 0.27);
  // the plant is the profile's, unchanged by the design section
  EXPECT_DOUBLE_EQ(designed.pneumatics.valve.flow_gain_kg_per_s_v, 6.7e-3);
  // the same from an experiment naming the profile
  const std::string exp = WriteTemp("designed_experiment.yaml", "robot: " + robot + kValid);
  EXPECT_DOUBLE_EQ(LoadExperiment(exp).pva.plant.flow_gain_kg_per_s_v, 2.5e-3);
  // the rig profile has no design section: the paper's design on Table 1 stays
  ExperimentSpec rig = designed;
  ApplyRobotProfile(std::string(PNEUMARM_SOURCE_DIR) + "/config/robot_rig.yaml", &rig);
  EXPECT_DOUBLE_EQ(rig.pva.plant.flow_gain_kg_per_s_v,
                   control::PlantModelParams{}.flow_gain_kg_per_s_v);
  EXPECT_LT(rig.pneumatics.valve.flow_gain_kg_per_s_v, 3e-3);
  // a bad value names its key
  const std::string bad =
      WriteTemp("robot_bad_design.yaml", text +
                                             "controller_design:\n  flow_gain_kg_per_s_v: -1\n"
                                             "  viscous_n_s_per_m: 400\n");
  try {
    ApplyRobotProfile(bad, &rig);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller_design.flow_gain_kg_per_s_v"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pneumarm::experiment

namespace pneumarm::experiment {
namespace {

// the P->B dead zone of a symmetric valve follows dead_zone_fraction on every path that
// sets it: the file with the key written and read again, the sweep's and --set's
// WithValues (which Python's setters call) and a SetField on the profile in memory give
// the same profile; given, the key no longer follows; written, the profile still does
TEST(WithValues, TheSymmetricValvesSecondDeadZoneFollowsAsInTheFile) {
  const ExperimentSpec base = ReadExperimentSpec(kDir + "mass_134_ppva.yaml");
  ASSERT_FALSE(base.profile.pneumatics.valve.dead_zone_negative_given);
  const std::string robot = pneumarm::testing::ReadText(base.robot_file);
  const std::string from = "dead_zone_fraction: 0.05";
  ASSERT_NE(robot.find(from), std::string::npos);
  ASSERT_EQ(robot.find("dead_zone_negative_fraction"), std::string::npos);
  std::string edited = robot;
  edited.replace(edited.find(from), from.size(), "dead_zone_fraction: 0.08");
  const spec::RobotProfile in_file = spec::ReadRobotProfile(WriteTemp("follow_robot.yaml", edited));

  const KeyValues set{{{"robot.pneumatics.valve.dead_zone_fraction", YAML::Node("0.08")}},
                      "--set"};
  const ExperimentSpec with = WithValues(base, set);
  spec::RobotProfile in_memory = base.profile;
  spec::SetField(in_memory, "pneumatics.valve.dead_zone_fraction", YAML::Node("0.08"), "test");
  for (const spec::RobotProfile* p :
       std::vector<const spec::RobotProfile*>{&in_file, &with.profile, &in_memory}) {
    EXPECT_EQ(p->pneumatics.valve.dead_zone_negative_fraction, 0.08);
    EXPECT_FALSE(p->pneumatics.valve.dead_zone_negative_given);
    EXPECT_EQ(spec::WriteRobotProfile(*p, {"t"}), spec::WriteRobotProfile(in_file, {"t"}));
  }
  // the run's valve is the profile's: both sides at 8 %
  EXPECT_EQ(with.pneumatics.valve.dead_zone_negative_fraction, 0.08);
  // WithValues twice keeps the first's: the second sets on the first's profile
  const ExperimentSpec twice =
      WithValues(with, {{{"robot.pneumatics.valve.null_offset_v", YAML::Node("0.01")}}, "--set"});
  EXPECT_EQ(twice.profile.pneumatics.valve.dead_zone_fraction, 0.08);
  EXPECT_EQ(twice.profile.pneumatics.valve.dead_zone_negative_fraction, 0.08);

  // written, the key is absent and the profile read back follows
  const std::string written = spec::WriteRobotProfile(with.profile, {"t"});
  EXPECT_EQ(written.find("dead_zone_negative_fraction"), std::string::npos);
  // given, it stays when the other is set, and is written
  const ExperimentSpec given = WithValues(
      base, {{{"robot.pneumatics.valve.dead_zone_negative_fraction", YAML::Node("0.03")},
              {"robot.pneumatics.valve.dead_zone_fraction", YAML::Node("0.06")}},
             "--set"});
  EXPECT_EQ(given.profile.pneumatics.valve.dead_zone_fraction, 0.06);
  EXPECT_EQ(given.profile.pneumatics.valve.dead_zone_negative_fraction, 0.03);
  EXPECT_TRUE(given.profile.pneumatics.valve.dead_zone_negative_given);
  EXPECT_NE(spec::WriteRobotProfile(given.profile, {"t"}).find("dead_zone_negative_fraction: 0.03"),
            std::string::npos);
  // a fraction set in memory without the flag (a fit's) differs, so it neither follows
  // nor is left out
  spec::RobotProfile fitted = base.profile;
  fitted.pneumatics.valve.dead_zone_negative_fraction = 0.04;
  spec::SetField(fitted, "pneumatics.valve.dead_zone_fraction", YAML::Node("0.07"), "test");
  EXPECT_EQ(fitted.pneumatics.valve.dead_zone_negative_fraction, 0.04);
  EXPECT_NE(spec::WriteRobotProfile(fitted, {"t"}).find("dead_zone_negative_fraction: 0.04"),
            std::string::npos);
}

}  // namespace
}  // namespace pneumarm::experiment
