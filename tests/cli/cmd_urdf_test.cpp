// pneumarm urdf: the exported file passes urdfdom's check_urdf, and an unwritable path
// is exit code 2.

#include <gtest/gtest.h>

#include <string>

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

}  // namespace
}  // namespace pneumarm::sim
