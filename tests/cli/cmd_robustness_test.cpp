// pneumarm robustness: the rig profile's maps written and printed, bad input exit code 2
// with nothing written.

#include <gtest/gtest.h>

#include "pneumarm/spec/robot_profile.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/files.hpp"
#include "../support/run_command.hpp"

namespace {

using pneumarm::testing::RunPneumarm;
namespace fs = std::filesystem;

const std::string kSource = PNEUMARM_SOURCE_DIR;

fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  return dir;
}

TEST(RobustnessCli, RigProfileMapsAndJson) {
  const fs::path out = Fresh("robustness_cli_rig");
  const auto r = RunPneumarm("robustness --robot " + kSource + "/config/robot_rig.yaml --out " +
                             out.string() + " --json 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json printed = nlohmann::json::parse(r.out);
  const nlohmann::json written =
      nlohmann::json::parse(pneumarm::testing::ReadText(out / "robustness.json"));
  EXPECT_EQ(printed, written);
  // the rig's loop delay and its fitted k_q are the true plant's, as the profile holds them
  const pneumarm::spec::RobotProfile rig =
      pneumarm::spec::ReadRobotProfile(kSource + "/config/robot_rig.yaml");
  EXPECT_GT(rig.pneumatics.loop_delay_s, 0.0);
  EXPECT_NEAR(written["delay_s"].get<double>(), rig.pneumatics.loop_delay_s, 1e-12);
  EXPECT_NEAR(written["truth"]["flow_gain_kg_per_s_v"].get<double>(),
              rig.pneumatics.valve.flow_gain_kg_per_s_v, 1e-12);
  ASSERT_EQ(written["maps"].size(), 10u);
  ASSERT_EQ(written["masses_kg"].size(), 201u);
  for (const auto& m : written["maps"]) {
    ASSERT_EQ(m["spectral_radius"].size(), 81u) << m["parameter"];
    // PPVA with exact estimates at this delay is stable everywhere
    if (m["controller"] == "ppva" && m["parameter"] != "loop_delay") {
      EXPECT_LT(m["max_spectral_radius"].get<double>(), 1.0) << m["parameter"];
    }
  }
  for (const char* p : {"mass", "flow_gain", "supply_pressure", "viscous_friction", "loop_delay"}) {
    EXPECT_TRUE(fs::exists(out / ("robustness_" + std::string(p) + ".png"))) << p;
  }
  EXPECT_TRUE(fs::exists(out / ".pneumarm-output"));
}

TEST(RobustnessCli, BadInputIsExitCode2AndWritesNothing) {
  const fs::path out = Fresh("robustness_cli_bad");
  const std::string broken = ::testing::TempDir() + "/robustness_cli_broken.yaml";
  std::ofstream(broken) << "pneumatics:\n  cylinder: [1, 2\n";
  const std::string range = ::testing::TempDir() + "/robustness_cli_range.yaml";
  std::ofstream(range) << "pneumatics:\n  loop_delay:\n    valve_command_s: -1\n";
  const std::string user_file = ::testing::TempDir() + "/robustness_cli_user.txt";
  std::ofstream(user_file) << "mine\n";
  for (const std::string& args :
       {"robustness --out " + out.string() + " --robot " + broken,
        "robustness --out " + out.string() + " --robot " + range,
        "robustness --out " + out.string() + " --robot /nonexistent.yaml",
        "robustness --out " + out.string() + " --experiment " + kSource +
            "/config/experiments/open_loop_steps.yaml",
        "robustness --out " + out.string() + " --mass 3",
        "robustness --robot " + kSource + "/config/robot.yaml", "robustness --out " + user_file}) {
    const auto r = RunPneumarm(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(pneumarm::testing::ReadText(user_file), "mine\n");
  // the messages name what is wrong and where
  const auto r = RunPneumarm("robustness --out " + out.string() + " --robot " + range);
  EXPECT_NE(r.out.find("valve_command_s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(range), std::string::npos) << r.out;
}

}  // namespace
