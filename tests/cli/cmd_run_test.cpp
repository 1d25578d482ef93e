// pneumarm run: exit code 2 on bad input with no output folder left, and a short run
// writing its log and metrics, byte-identical when repeated.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "../support/files.hpp"
#include "../support/run_command.hpp"
#include "pneumarm/experiment/run_log.hpp"

namespace pneumarm::experiment {
namespace {

const std::string kDir = std::string(PNEUMARM_SOURCE_DIR) + "/config/experiments/";

int ExitCodeOf(const std::string& args) { return pneumarm::testing::RunPneumarm(args).exit_code; }

TEST(RunCli, BadInputIsExitCode2AndLeavesNoOutputFolder) {
  const std::filesystem::path out =
      std::filesystem::path(::testing::TempDir()) / "pneumarm_bad_run";
  std::filesystem::remove_all(out);
  const std::string bad = ::testing::TempDir() + "/bad_period.yaml";
  std::ofstream(bad) << "control_period_s: -1\ncontroller: {type: ppva}\n";
  EXPECT_EQ(ExitCodeOf("run " + bad + " --out " + out.string()), 2);
  EXPECT_EQ(ExitCodeOf("run /nonexistent.yaml --out " + out.string()), 2);
  // a bad pneumatic parameter in the robot file the experiment names
  const std::string robot = ::testing::TempDir() + "/bad_robot.yaml";
  std::ofstream(robot) << "pneumatics: {cylinder: {area_m2: -8.04e-4}}\nsensors: {}\n";
  const std::string uses_robot = ::testing::TempDir() + "/uses_bad_robot.yaml";
  std::ofstream(uses_robot) << "robot: " << robot << "\ncontroller: {type: ppva}\n";
  EXPECT_EQ(ExitCodeOf("run " + uses_robot + " --out " + out.string()), 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& entry : std::filesystem::directory_iterator(out.parent_path())) {
    EXPECT_EQ(entry.path().filename().string().rfind("pneumarm_bad_run", 0), std::string::npos)
        << "left behind: " << entry.path();
  }
}

// what is left in the folder of `out` with a name starting like it
std::vector<std::string> LeftBehind(const std::filesystem::path& out) {
  std::vector<std::string> left;
  for (const auto& entry : std::filesystem::directory_iterator(out.parent_path())) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(out.filename().string(), 0) == 0) left.push_back(name);
  }
  return left;
}

TEST(RunCli, RefusesTheRk4IntegratorNamingItAndTheModel) {
  // RK4 blended the pneumatic states silently: p2 173 bar, the piston past its stop
  const std::filesystem::path experiment = pneumarm::testing::ExperimentWithEditedModel(
      "pneumarm_run_rk4", "mass_134_ppva.yaml", "cylindrical_arm.xml", "integrator=\"Euler\"",
      "integrator=\"RK4\"");
  const std::filesystem::path out = experiment.parent_path() / "out";
  const auto r = pneumarm::testing::RunPneumarm("run " + experiment.string() + " --out " +
                                                out.string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("scene.xml: model: integrator \"RK4\" is not supported"),
            std::string::npos)
      << r.out;
  EXPECT_TRUE(LeftBehind(out).empty());
}

TEST(RunCli, AMujocoErrorMidRunIsExitCode2AndLeavesNothing) {
  // a stack MuJoCo compiles the model with but overflows in the first periods: it was
  // "internal error" with exit code 1
  const std::filesystem::path experiment = pneumarm::testing::ExperimentWithEditedModel(
      "pneumarm_run_nstack", "variable_ppva.yaml", "scene.xml", "<statistic",
      "<size nstack=\"200\"/>\n  <statistic");
  const std::filesystem::path out = experiment.parent_path() / "out";
  const auto r = pneumarm::testing::RunPneumarm("run " + experiment.string() + " --out " +
                                                out.string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("pneumarm: error: MuJoCo: Stack overflow"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("<size nstack>"), std::string::npos) << r.out;
  EXPECT_TRUE(LeftBehind(out).empty());
}

TEST(RunCli, WritesLogAndMetrics) {
  const std::filesystem::path out = std::filesystem::path(::testing::TempDir()) / "pneumarm_run";
  const std::string spec = ::testing::TempDir() + "/short_run.yaml";
  std::ifstream in(kDir + "mass_134_ppva.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  s.replace(s.find("duration_s: 60"), 14, "duration_s: 3");
  std::ofstream(spec) << s;
  ASSERT_EQ(ExitCodeOf("run " + spec + " --out " + out.string()), 0);
  EXPECT_TRUE(std::filesystem::exists(out / "log.csv"));
  EXPECT_TRUE(std::filesystem::exists(out / "metrics.json"));
  const std::vector<LogRow> rows = ReadLogCsv(out / "log.csv");
  EXPECT_EQ(rows.size(), std::lround(3.0 / 1.8e-3) + 1u);

  // the same file run twice gives byte-identical outputs
  const std::filesystem::path again =
      std::filesystem::path(::testing::TempDir()) / "pneumarm_run_again";
  ASSERT_EQ(ExitCodeOf("run " + spec + " --out " + again.string()), 0);
  const auto bytes = [](const std::filesystem::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const char* f : {"log.csv", "metrics.json"}) {
    EXPECT_EQ(bytes(out / f), bytes(again / f)) << f;
  }
}

}  // namespace
}  // namespace pneumarm::experiment
