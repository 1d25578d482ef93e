// pneumarm inertia: the JSON has the paper's three poses first, each with the m_E of
// both models (86.5, 134, 180.5 kg), the trajectory CSV has Fig. 6's samples, and bad
// flags are exit code 2.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../support/files.hpp"
#include "../support/run_command.hpp"

namespace {

using pneumarm::testing::RunCommand;
using pneumarm::testing::RunPneumarm;

TEST(InertiaCli, JsonHasThePapersThreePosesAndMasses) {
  // stdout only: the JSON document
  const auto r = RunCommand(PNEUMARM_BINARY_DIR "/bin/pneumarm inertia --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const auto& poses = j.at("poses");
  ASSERT_GT(poses.size(), 3u);
  struct Expected {
    const char* name;
    double q3_m, q4_rad, me_kg;
  };
  const Expected expected[] = {{"minimum_inertia", 0.0, 2.817, 86.5},
                               {"intermediate_inertia", 0.25, 2.817, 134.0},
                               {"maximum_inertia", 0.3, 0.1185, 180.5}};
  for (int i = 0; i < 3; ++i) {
    const auto& p = poses.at(i);
    EXPECT_EQ(p.at("name"), expected[i].name);
    ASSERT_EQ(p.at("q").size(), 5u);  // joints 1-5, model order
    EXPECT_DOUBLE_EQ(p.at("q").at(2).get<double>(), expected[i].q3_m);
    EXPECT_DOUBLE_EQ(p.at("q").at(3).get<double>(), expected[i].q4_rad);
    EXPECT_NEAR(p.at("mE_mujoco").get<double>(), expected[i].me_kg, 1e-3 * expected[i].me_kg);
    EXPECT_NEAR(p.at("mE_steiner").get<double>(), expected[i].me_kg, 1e-3 * expected[i].me_kg);
  }
  // Steiner is exact where its assumptions hold; q5 is what it neglects
  EXPECT_LT(j.at("max_rel_error").get<double>(), 1e-9);
  EXPECT_GT(j.at("max_rel_error_all_joints").get<double>(), j.at("max_rel_error").get<double>());
  EXPECT_NE(j.at("worst").at("q").at(4).get<double>(), 0.0);
}

TEST(InertiaCli, TableNamesBothModelsAndTheKeyframes) {
  const auto r = RunPneumarm("inertia");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* s : {"Steiner", "MuJoCo", "minimum_inertia", "maximum_inertia", "[kg]"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  }
}

TEST(InertiaCli, TrajectoryCsvHasASampleEvery10MsOver60S) {
  const std::string csv = ::testing::TempDir() + "/pneumarm_inertia_trajectory.csv";
  const auto r = RunPneumarm("inertia --q3-points 2 --q4-points 2 --trajectory " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::istringstream text(pneumarm::testing::ReadText(csv));
  std::string line;
  std::getline(text, line);
  EXPECT_EQ(line, "t,q3,q4,mE_steiner,mE_mujoco");
  int rows = 0;
  std::string last;
  while (std::getline(text, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 6001);  // 0, 0.01, ..., 60 s
  EXPECT_EQ(last.rfind("60.00,", 0), 0u) << last;
}

TEST(InertiaCli, BadInputIsExitCode2) {
  EXPECT_EQ(RunPneumarm("inertia --q3-points 1").exit_code, 2);
  EXPECT_EQ(RunPneumarm("inertia --q4-points 5000").exit_code, 2);
  // 1000 x 1000 points took minutes; the grid is bounded and the message says so
  const auto big = RunPneumarm("inertia --q3-points 1000 --q4-points 1000");
  EXPECT_EQ(big.exit_code, 2) << big.out;
  EXPECT_NE(big.out.find("at most 10000 points"), std::string::npos) << big.out;
  EXPECT_EQ(RunPneumarm("inertia --model /nonexistent/scene.xml").exit_code, 2);
  EXPECT_EQ(RunPneumarm("inertia --trajectory /nonexistent/dir/m.csv").exit_code, 2);
}

TEST(InertiaCli, TrajectoryReplacesAnEarlierOneButNotAnotherFile) {
  const auto dir = pneumarm::testing::FreshTempDir("inertia_cli_trajectory_out");
  const auto theirs = dir / "budget.csv";
  std::ofstream(theirs) << "month,amount\n";
  const auto r = RunPneumarm("inertia --q3-points 2 --q4-points 2 --trajectory " + theirs.string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--trajectory '" + theirs.string() + "'"), std::string::npos) << r.out;
  EXPECT_EQ(pneumarm::testing::ReadText(theirs), "month,amount\n");
  const auto ours = dir / "fig6.csv";
  const std::string args = "inertia --q3-points 2 --q4-points 2 --trajectory " + ours.string();
  ASSERT_EQ(RunPneumarm(args).exit_code, 0);
  EXPECT_EQ(RunPneumarm(args).exit_code, 0);
}

}  // namespace
