// pneumarm urdf: the exported file passes urdfdom's check_urdf, and an unwritable path
// is exit code 2.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/files.hpp"

#include "../support/run_command.hpp"

namespace pneumarm::sim {
namespace {

TEST(UrdfCli, CheckUrdfAcceptsTheCommandsOutput) {
  const std::string out = ::testing::TempDir() + "/pneumarm_arm.urdf";
  const pneumarm::testing::CommandResult r = pneumarm::testing::RunPneumarm("urdf --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const pneumarm::testing::CommandResult check =
      pneumarm::testing::RunCommand("check_urdf " + out + " 2>&1");
  EXPECT_EQ(check.exit_code, 0) << check.out;
}

TEST(UrdfCli, UnwritablePathIsExitCode2) {
  const pneumarm::testing::CommandResult r =
      pneumarm::testing::RunPneumarm("urdf --out /nonexistent/dir/a.urdf");
  EXPECT_EQ(r.exit_code, 2) << r.out;
}

TEST(UrdfCli, OutReplacesAnEarlierExportButNotAnotherFileOrAFolder) {
  namespace fs = std::filesystem;
  const fs::path dir = pneumarm::testing::FreshTempDir("pneumarm_urdf_out");
  const fs::path out = dir / "arm.urdf";
  ASSERT_EQ(pneumarm::testing::RunPneumarm("urdf --out " + out.string()).exit_code, 0);
  EXPECT_EQ(pneumarm::testing::RunPneumarm("urdf --out " + out.string()).exit_code, 0);
  // a URDF someone wrote by hand, a folder
  std::ofstream(dir / "mine.urdf") << "<robot name=\"mine\"/>\n";
  fs::create_directories(dir / "folder.urdf");
  for (const char* name : {"mine.urdf", "folder.urdf"}) {
    const auto r = pneumarm::testing::RunPneumarm("urdf --out " + (dir / name).string());
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find((dir / name).string()), std::string::npos) << r.out;
  }
  EXPECT_EQ(pneumarm::testing::ReadText(dir / "mine.urdf"), "<robot name=\"mine\"/>\n");
}

}  // namespace
}  // namespace pneumarm::sim
