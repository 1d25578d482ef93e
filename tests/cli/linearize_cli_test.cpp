// pneumarm linearize: the built program's JSON against eq. 5, and exit code 2 on bad input.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "pneumarm/control/plant_model.hpp"

namespace {

struct Result {
  int exit_code = -1;
  std::string out;  // stdout and stderr
};

Result RunPneumarm(const std::string& args) {
  const std::string command = std::string(PNEUMARM_BINARY_DIR "/bin/pneumarm ") + args + " 2>&1";
  Result result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) result.out += buffer;
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

TEST(LinearizeCli, IdealPlantJsonAgreesWithEq5) {
  const Result r = RunPneumarm("linearize --mass 134 --json --ideal");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const pneumarm::control::LinearModel eq5 =
      pneumarm::control::Eq5(pneumarm::control::PlantModelParams{}, 134.0);
  EXPECT_NEAR(j.at("eq5").at("b0").get<double>(), eq5.b0, 1e-9 * eq5.b0);
  EXPECT_NEAR(j.at("eq5").at("a1").get<double>(), eq5.a1, 1e-9 * eq5.a1);
  EXPECT_NEAR(j.at("eq5").at("a2").get<double>(), eq5.a2, 1e-9 * eq5.a2);
  EXPECT_NEAR(j.at("identified").at("b0").get<double>() / eq5.b0, 1.0, 3e-3);
  EXPECT_NEAR(j.at("identified").at("a1").get<double>() / eq5.a1, 1.0, 5e-3);
  EXPECT_NEAR(j.at("identified").at("a2").get<double>() / eq5.a2, 1.0, 3e-2);
}

TEST(LinearizeCli, BadInputIsExitCode2) {
  EXPECT_EQ(RunPneumarm("linearize --mass 5 --json").exit_code, 2);
  EXPECT_EQ(RunPneumarm("linearize --json").exit_code, 2);
  EXPECT_EQ(RunPneumarm("linearize --mass 134 --config /nonexistent.yaml").exit_code, 2);
}

}  // namespace
