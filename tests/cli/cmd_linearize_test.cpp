// pneumarm linearize: the built program's JSON against eq. 5, and exit code 2 on bad input.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include "../support/run_command.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "pneumarm/control/plant_model.hpp"

namespace {

using Result = pneumarm::testing::CommandResult;
using pneumarm::testing::RunPneumarm;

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

TEST(LinearizeCli, MassAndCommandOutsideTheirRangesAreRefused) {
  for (const char* mass : {"1e308", "1e-308", "nan"}) {
    const Result r = RunPneumarm(std::string("linearize --json --mass ") + mass);
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("--mass: expected a number from 1 to 10000 kg"), std::string::npos)
        << r.out;
  }
  // the valve's range is +-5 V (config/robot.yaml)
  for (const char* command : {"99", "-5.5", "nan"}) {
    const Result r = RunPneumarm(std::string("linearize --json --mass 134 --command ") + command);
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("--command: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("outside the valve's range of +-5 V"), std::string::npos) << r.out;
  }
}

TEST(LinearizeCli, BadInputIsExitCode2) {
  EXPECT_EQ(RunPneumarm("linearize --mass 5 --json").exit_code, 2);
  EXPECT_EQ(RunPneumarm("linearize --json").exit_code, 2);
  EXPECT_EQ(RunPneumarm("linearize --mass 134 --config /nonexistent.yaml").exit_code, 2);
}

}  // namespace
