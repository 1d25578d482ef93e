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

// --fix names unknowns of the set, each with a stated value, before any run
TEST(CalibrateCli, ABadHeldSetIsExitCode2BeforeAnyRun) {
  const fs::path dir = pneumarm::testing::FreshTempDir("calibrate_cli_fix");
  const std::string out = " --out " + (dir / "rig.yaml").string();
  const auto unknown = RunPneumarm("calibrate --fix viscous_gain" + out);
  EXPECT_EQ(unknown.exit_code, 2) << unknown.out;
  EXPECT_NE(unknown.out.find("'viscous_gain' is not one of the unknowns"), std::string::npos)
      << unknown.out;
  const auto no_value = RunPneumarm("calibrate --fix loop_delay_s,dead_zone_fraction" + out);
  EXPECT_EQ(no_value.exit_code, 2) << no_value.out;
  EXPECT_NE(no_value.out.find("--fixed-values"), std::string::npos) << no_value.out;
  const auto both = RunPneumarm("calibrate --fix none --fit-all" + out);
  EXPECT_EQ(both.exit_code, 2) << both.out;
  // a profile whose delay lies outside the calibration's bounds, held
  {
    std::ofstream slow(dir / "slow.yaml");
    slow << "pneumatics:\n  loop_delay: {valve_command_s: 0.05}\nsensors: {}\n";
  }
  const auto outside = RunPneumarm("calibrate --fix loop_delay_s --fixed-values " +
                                   (dir / "slow.yaml").string() + out);
  EXPECT_EQ(outside.exit_code, 2) << outside.out;
  EXPECT_NE(outside.out.find("slow.yaml: pneumatics.loop_delay.valve_command_s"), std::string::npos)
      << outside.out;
  EXPECT_FALSE(fs::exists(dir / "rig.yaml"));
}

}  // namespace
