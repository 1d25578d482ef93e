// pneumarm gains: the built program's JSON against the library, and exit code 2 on bad input.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include "../support/run_command.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/control/pole_placement.hpp"

namespace {

using Result = pneumarm::testing::CommandResult;
using pneumarm::testing::RunPneumarm;

TEST(GainsCli, JsonMatchesTheDesignAt134Kg) {
  const Result r = RunPneumarm("gains --mass 134 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  using namespace pneumarm::control;
  const LinearModel model = Eq5(PlantModelParams{}, 134.0);
  const PvaGains gains = GainsFromModel(model, DesignCoefficients(PoleSpec{}));
  EXPECT_NEAR(j.at("b0").get<double>(), model.b0, 1e-9 * model.b0);
  EXPECT_NEAR(j.at("a1").get<double>(), model.a1, 1e-9 * model.a1);
  EXPECT_NEAR(j.at("a2").get<double>(), model.a2, 1e-9 * model.a2);
  EXPECT_NEAR(j.at("kp").get<double>(), gains.kp, 1e-9 * gains.kp);
  EXPECT_NEAR(j.at("kv").get<double>(), gains.kv, 1e-9 * gains.kv);
  EXPECT_NEAR(j.at("ka").get<double>(), gains.ka, 1e-9 * gains.ka);
  EXPECT_NEAR(j.at("kp").get<double>(), 17.9, 0.1);  // DESIGN.md
  // the paper's poles: -2.86 +- 4.95i, -28.6
  const auto& poles = j.at("poles");
  ASSERT_EQ(poles.size(), 3u);
  EXPECT_NEAR(poles[0][0].get<double>(), -2.86, 0.005);
  EXPECT_NEAR(poles[0][1].get<double>(), 4.95, 0.005);
  EXPECT_NEAR(poles[1][1].get<double>(), -4.95, 0.005);
  EXPECT_NEAR(poles[2][0].get<double>(), -28.6, 0.05);
  EXPECT_EQ(poles[2][1].get<double>(), 0.0);
}

TEST(GainsCli, TableNamesTheUnits) {
  const Result r = RunPneumarm("gains --mass 86.5");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* unit : {"V/m", "V s/m", "V s^2/m", "m/(V s^3)", "rad/s"}) {
    EXPECT_NE(r.out.find(unit), std::string::npos) << unit << "\n" << r.out;
  }
}

TEST(GainsCli, AMassOutside1To10000KgIsAnInputError) {
  // 1e-308 kg printed inf and NaN gains with exit code 0; the limits are stated as
  // such, not as CLI11's 309-digit bounds
  for (const char* mass : {"-1", "0", "1e-308", "0.5", "1e308", "nan", "inf"}) {
    const Result r = RunPneumarm(std::string("gains --json --mass ") + mass);
    EXPECT_EQ(r.exit_code, 2) << mass << "\n" << r.out;
    EXPECT_NE(r.out.find("--mass: expected a number from 1 to 10000 kg, got '" +
                         std::string(mass) + "'"),
              std::string::npos)
        << r.out;
    EXPECT_LT(r.out.size(), 200u) << r.out;
  }
  EXPECT_EQ(RunPneumarm("gains --json --mass 1").exit_code, 0);
  EXPECT_EQ(RunPneumarm("gains --json --mass 10000").exit_code, 0);
  EXPECT_EQ(RunPneumarm("gains").exit_code, 2);
  EXPECT_EQ(RunPneumarm("gains --mass heavy").exit_code, 2);
}

TEST(GainsCli, HelpDescribesTheCommand) {
  const Result r = RunPneumarm("gains --help");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("--mass"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("eq. 12"), std::string::npos) << r.out;
}

}  // namespace
