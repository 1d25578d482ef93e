// The pneumarm program itself: one subcommand required, every subcommand listed in the
// help, the version, and parse errors as exit code 2.

#include <gtest/gtest.h>

#include <string>

#include "../support/run_command.hpp"

namespace {

using pneumarm::testing::RunPneumarm;

TEST(MainCli, HelpListsEverySubcommand) {
  const auto r = RunPneumarm("--help");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* cmd : {"inertia", "urdf", "run", "reproduce", "gains", "linearize", "emulate",
                          "deploy", "render", "sweep"}) {
    EXPECT_NE(r.out.find(std::string("  ") + cmd), std::string::npos) << cmd;
  }
}

TEST(MainCli, VersionIsPrinted) {
  const auto r = RunPneumarm("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("pneumarm 0.1.0"), std::string::npos) << r.out;
}

TEST(MainCli, NoOrAnUnknownSubcommandIsExitCode2) {
  EXPECT_EQ(RunPneumarm("").exit_code, 2);
  EXPECT_EQ(RunPneumarm("fly").exit_code, 2);
  EXPECT_EQ(RunPneumarm("gains --no-such-flag").exit_code, 2);
}

}  // namespace
