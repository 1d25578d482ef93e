// pneumarm calibrate: bad input is refused before any run, with exit code 2 and no
// profile written (a calibration itself takes minutes: bench/calibration_bench.cpp
// times its evaluation, tests/identify its pieces).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/files.hpp"
#include "../support/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using pneumarm::testing::RunPneumarm;

TEST(CalibrateCli, TooSmallABudgetIsExitCode2) {
  const fs::path out = pneumarm::testing::FreshTempDir("calibrate_cli_budget") / "rig.yaml";
  const auto r = RunPneumarm("calibrate --max-evaluations 3 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--max-evaluations"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CalibrateCli, AnUnknownSetOfUnknownsIsExitCode2) {
  const fs::path out = pneumarm::testing::FreshTempDir("calibrate_cli_unknowns") / "rig.yaml";
  const auto r = RunPneumarm("calibrate --unknowns viscous --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--unknowns"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("hysteresis"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CalibrateCli, ABadSeedCountOrAlgorithmIsExitCode2) {
  const fs::path out = pneumarm::testing::FreshTempDir("calibrate_cli_seeds") / "rig.yaml";
  const auto seeds = RunPneumarm("calibrate --seeds 0 --out " + out.string());
  EXPECT_EQ(seeds.exit_code, 2) << seeds.out;
  EXPECT_NE(seeds.out.find("--seeds"), std::string::npos) << seeds.out;
  const auto algorithm = RunPneumarm("calibrate --algorithm simplex --out " + out.string());
  EXPECT_EQ(algorithm.exit_code, 2) << algorithm.out;
  EXPECT_NE(algorithm.out.find("--algorithm"), std::string::npos) << algorithm.out;
  EXPECT_NE(algorithm.out.find("crs2"), std::string::npos) << algorithm.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CalibrateCli, ABadBaseProfileIsRefusedBeforeAnyRun) {
  const fs::path dir = pneumarm::testing::FreshTempDir("calibrate_cli_base");
  {
    std::ofstream bad(dir / "robot.yaml");
    bad << "pneumatics:\n  valve: {null_offset_v: 9}\nsensors: {}\n";
  }
  const auto r = RunPneumarm("calibrate --robot " + (dir / "robot.yaml").string() + " --out " +
                             (dir / "rig.yaml").string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("null_offset_v"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "rig.yaml"));
}

TEST(CalibrateCli, AnUnwritableOutputIsRefusedBeforeAnyRun) {
  const auto r = RunPneumarm("calibrate --out /nonexistent_folder/rig.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent_folder"), std::string::npos) << r.out;
}

// --report replaces only a report calibrate wrote: a user's JSON file is refused before
// any run, and the profile is not written
TEST(CalibrateCli, AReportOverAnotherFileIsRefusedBeforeAnyRun) {
  const fs::path dir = pneumarm::testing::FreshTempDir("calibrate_cli_report");
  {
    std::ofstream mine(dir / "notes.json");
    mine << "{\"mine\": true}\n";
  }
  const auto r = RunPneumarm("calibrate --report " + (dir / "notes.json").string() + " --out " +
                             (dir / "rig.yaml").string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--report"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "rig.yaml"));
  const auto points = RunPneumarm("calibrate --profile-points 1 --out " + (dir / "rig.yaml").string());
  EXPECT_EQ(points.exit_code, 2) << points.out;
}

}  // namespace
