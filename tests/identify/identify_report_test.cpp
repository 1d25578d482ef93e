// The identification report: JSON, text and profile fragment carry the fitted model,
// what eq. 5 implies and eq. 12's gains at it; the figure is a PNG drawn by gnuplot.

#include "pneumarm/identify/identify_report.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>

namespace pneumarm::identify {
namespace {

// a log of eq. 5 at 150 kg with Table 1's values, noise-free
LogSignals ModelLog(const control::LinearModel& model) {
  LogSignals log;
  log.file = "model.csv";
  log.period_s = 1.8e-3;
  for (int k = 0; k < 2500; ++k) {
    log.t_s.push_back(k * log.period_s);
    log.u_v.push_back((k / 30) % 2 == 0 ? 0.05 : -0.05);
  }
  log.y_m = SimulateLinearModel(model, 0.0, {0.225, 0.0, 0.0}, log.u_v, log.period_s);
  return log;
}

TEST(IdentifyReport, ImpliedValuesAndGainsAreThoseOfTheModel) {
  const control::PlantModelParams table1;
  const control::LinearModel truth = control::Eq5(table1, 150.0);
  const IdentifyReport r = IdentifyLinear(ModelLog(truth), table1, "robot.yaml");
  EXPECT_NEAR(r.implied.mass_kg, 150.0, 0.5);
  EXPECT_NEAR(r.implied.flow_gain_kg_per_s_v, table1.flow_gain_kg_per_s_v, 1e-3 * 6.7e-3);
  EXPECT_NEAR(r.implied.viscous_n_s_per_m, table1.viscous_friction_n_s_per_m, 1.0);
  const control::PvaGains expected =
      control::GainsFromModel(truth, control::DesignCoefficients(control::PoleSpec{}));
  EXPECT_NEAR(r.gains.kp, expected.kp, 1e-3 * expected.kp);
  EXPECT_NEAR(r.gains.kv, expected.kv, 1e-3 * std::abs(expected.kv));
  EXPECT_NEAR(r.gains.ka, expected.ka, 1e-3 * std::abs(expected.ka));

  const nlohmann::ordered_json j = ReportJson(r);
  EXPECT_DOUBLE_EQ(j["linear_model"]["a1_per_s2"].get<double>(), r.linear.model.a1);
  EXPECT_DOUBLE_EQ(j["pva_gains"]["kp_v_per_m"].get<double>(), r.gains.kp);
  EXPECT_EQ(j["rows"].get<std::size_t>(), 2500u);

  const std::string text = ReportText(r);
  EXPECT_NE(text.find("m_E = 150.0"), std::string::npos) << text;
  EXPECT_EQ(text.find("warning"), std::string::npos) << text;

  const YAML::Node frag = YAML::Load(RobotFragment(r));
  EXPECT_NEAR(frag["pneumatics"]["friction"]["viscous_n_s_per_m"].as<double>(),
              r.implied.viscous_n_s_per_m, 1e-3);
  EXPECT_NE(RobotFragment(r).find("# log: model.csv"), std::string::npos);
}

TEST(IdentifyReport, APoorFitIsSaidSo) {
  const control::LinearModel truth = control::Eq5(control::PlantModelParams{}, 134.0);
  LogSignals log = ModelLog(truth);
  // a stuck piston in the held-out part: the model cannot predict it
  for (std::size_t k = 2000; k < log.y_m.size(); ++k) log.y_m[k] = log.y_m[1999] + 0.02;
  const IdentifyReport r = IdentifyLinear(log, control::PlantModelParams{}, "robot.yaml");
  EXPECT_GT(r.linear.nrmse_validation, kPoorFitNrmse);
  EXPECT_NE(ReportText(r).find("warning: validation NRMSE"), std::string::npos);
}

TEST(IdentifyReport, FigureIsAPng) {
  const control::LinearModel truth = control::Eq5(control::PlantModelParams{}, 134.0);
  const LogSignals log = ModelLog(truth);
  const IdentifyReport r = IdentifyLinear(log, control::PlantModelParams{}, "robot.yaml");
  const std::filesystem::path png = std::filesystem::path(::testing::TempDir()) / "identify_fit.png";
  std::filesystem::remove(png);
  WriteFitFigure(png, log, r);
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 10000u);
}

}  // namespace
}  // namespace pneumarm::identify
