// MuJoCo's own command-line tools (Debian package libmujoco-samples) accept the model.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include "../support/run_command.hpp"

namespace {

const std::string kScene = std::string(PNEUMARM_SOURCE_DIR) + "/mjcf/scene.xml";

// exit code and output (stdout and stderr) of a shell command
std::pair<int, std::string> RunShell(const std::string& command) {
  const pneumarm::testing::CommandResult r = pneumarm::testing::RunCommand(command + " 2>&1");
  return {r.exit_code, r.out};
}

TEST(MujocoTools, CompileAcceptsTheSceneWithoutWarning) {
  const std::string mjb = ::testing::TempDir() + "/pneumarm_scene.mjb";
  const auto [code, out] = RunShell("mujoco-compile " + kScene + " " + mjb);
  EXPECT_EQ(code, 0) << out;
  EXPECT_EQ(out.find("Error"), std::string::npos) << out;
  EXPECT_EQ(out.find("Warning"), std::string::npos) << out;
  EXPECT_NE(out.find("Done"), std::string::npos) << out;
  std::remove(mjb.c_str());
}

TEST(MujocoTools, TestxmlRoundTripsTheScene) {
  const auto [code, out] = RunShell("mujoco-testxml " + kScene);
  EXPECT_EQ(code, 0) << out;
  EXPECT_EQ(out.find("Error"), std::string::npos) << out;
  EXPECT_EQ(out.find("Warning"), std::string::npos) << out;
  // the saved and reloaded model differ only by rounding (camera frames from xyaxes)
  const std::size_t at = out.find("Max difference :");
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_LT(std::stod(out.substr(at + 16)), 1e-5) << out;
}

}  // namespace
