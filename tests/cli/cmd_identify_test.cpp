// pneumarm identify: a log made from a known third-order model gives the model back in
// the JSON, the profile fragment and the output folder; bad logs are exit code 2 with
// the reason, and leave no output behind.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/run_command.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "../support/excitation_log.hpp"
#include "pneumarm/identify/linear_fit.hpp"
#include "pneumarm/io/hw/run_log.hpp"

namespace pneumarm::identify {
namespace {

namespace fs = std::filesystem;

const control::LinearModel kModel{52.3, 28.7, 1.99};

// a 6 s log of kModel's response to a square-ish command, quantised to 5 um
std::string WriteModelLog(const std::string& name) {
  return pneumarm::testing::WriteLinearModelLog(::testing::TempDir() + "/" + name, kModel, 3334,
                                                {25, 75, 0.08, -0.04});
}

TEST(IdentifyCli, RecoversAKnownModelIntoJsonFragmentAndFolder) {
  const std::string log = WriteModelLog("identify_model_log.csv");
  const fs::path out = fs::path(::testing::TempDir()) / "identify_out";
  const fs::path fragment = fs::path(::testing::TempDir()) / "identify_fragment.yaml";
  fs::remove_all(out);
  fs::remove(fragment);
  const auto r = pneumarm::testing::RunCommand(std::string(PNEUMARM_BINARY_DIR "/bin/pneumarm ") +
                                               "identify " + log + " --json --out " + out.string() +
                                               " --robot-out " + fragment.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["linear_model"]["b0_m_per_v_s3"].get<double>(), kModel.b0, 0.01 * kModel.b0);
  EXPECT_NEAR(j["linear_model"]["a1_per_s2"].get<double>(), kModel.a1, 0.01 * kModel.a1);
  EXPECT_NEAR(j["linear_model"]["a2_per_s"].get<double>(), kModel.a2, 0.01 * kModel.a2);
  EXPECT_LT(j["nrmse_validation"].get<double>(), 0.1);
  // eq. 5 at Table 1 gives 52.3, 28.7, 1.99 at m_E = 134 kg
  EXPECT_NEAR(j["implied"]["equivalent_mass_kg"].get<double>(), 134.0, 2.0);
  EXPECT_GT(j["pva_gains"]["kp_v_per_m"].get<double>(), 0.0);
  for (const char* f : {"report.json", "report.txt", "robot_fragment.yaml", "fit.csv", "fit.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const YAML::Node y = YAML::LoadFile(fragment.string());
  const double kq = y["pneumatics"]["valve"]["flow_gain_kg_per_s_v"].as<double>();
  const double cf = y["pneumatics"]["friction"]["viscous_n_s_per_m"].as<double>();
  EXPECT_NEAR(kq, 6.7e-3, 0.02 * 6.7e-3);
  EXPECT_NEAR(cf, 266.55, 0.02 * 266.55);
  std::ifstream in(fragment);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("# log: " + log), std::string::npos) << text;
  EXPECT_NE(text.find("# method: output-error"), std::string::npos) << text;
  EXPECT_NE(text.find("# fit: NRMSE"), std::string::npos) << text;
}

// a log as a rig's logger writes it: two time stamps 0.1 ms off the 1.8 ms grid (time
// accumulated in floating point), one of them at a switch of u (row 1600), and ten rows
// lost at 4.5 s: it identifies, the report says what was done with the time base; a
// tolerance below the jitter refuses it
TEST(IdentifyCli, AJitteredLogWithAGapIdentifies) {
  const LogSignals log =
      pneumarm::testing::LinearModelLog("jitter", kModel, 3334, {25, 75, 0.08, -0.04});
  const std::string path = ::testing::TempDir() + "/identify_jitter_log.csv";
  {
    std::ofstream out(path);
    out.precision(17);
    out << "t,y_d,y,e,u\n";
    for (std::size_t k = 0; k < log.u_v.size(); ++k) {
      if (k >= 2500 && k < 2510) continue;
      const double t = log.t_s[k] + (k == 800 || k == 1600 ? 0.1e-3 : 0.0);
      out << t << ",0.225," << std::round(log.y_m[k] / 5e-6) * 5e-6 << ",0," << log.u_v[k]
          << "\n";
    }
  }
  auto r = pneumarm::testing::RunPneumarm("identify " + path + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["time"]["jittered_steps"].get<int>(), 4);
  EXPECT_EQ(j["time"]["pieces"].get<int>(), 2);
  EXPECT_NEAR(j["time"]["gaps"][0]["length_s"].get<double>(), 11 * 1.8e-3, 1e-9);
  EXPECT_NE(j["time_base"].get<std::string>().find("resampled"), std::string::npos);
  EXPECT_NEAR(j["linear_model"]["a1_per_s2"].get<double>(), kModel.a1, 0.02 * kModel.a1);
  EXPECT_NEAR(j["linear_model"]["b0_m_per_v_s3"].get<double>(), kModel.b0, 0.02 * kModel.b0);
  r = pneumarm::testing::RunPneumarm("identify " + path + " --time-tolerance 0.01");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("line 803"), std::string::npos) << r.out;  // row 801, 1.7 ms late
}

// --validate: the identified model's prediction of another log of the same plant
// (another command) beside the nominal profile's; a bad validation log is refused
// before the fit
TEST(IdentifyCli, ValidateScoresTheIdentifiedModelOnAnotherLog) {
  const std::string log = WriteModelLog("identify_validate_fit.csv");
  const LogSignals other =
      pneumarm::testing::LinearModelLog("other", kModel, 3334, {40, 90, 0.06, -0.05});
  const std::string path = ::testing::TempDir() + "/identify_validate_other.csv";
  {
    std::ofstream out(path);
    out.precision(17);
    out << "t,y_d,y,e,u\n";
    for (std::size_t k = 0; k < other.u_v.size(); ++k) {
      out << other.t_s[k] << ",0.225," << std::round(other.y_m[k] / 5e-6) * 5e-6 << ",0,"
          << other.u_v[k] << "\n";
    }
  }
  auto r = pneumarm::testing::RunPneumarm("identify " + log + " --json --validate " + path);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["validate"]["rows"].get<int>(), 3334);
  EXPECT_LT(j["validate"]["linear"]["identified_nrmse_y"].get<double>(), 0.1);
  EXPECT_FALSE(j["validate"]["linear"].contains("nominal_nrmse_y"));  // no mass in the log
  r = pneumarm::testing::RunPneumarm("identify " + log + " --validate /nonexistent/other.csv");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/other.csv"), std::string::npos) << r.out;
}

TEST(IdentifyCli, BadLogsAreExitCode2WithTheReasonAndNoOutput) {
  const fs::path out = fs::path(::testing::TempDir()) / "identify_bad_out";
  fs::remove_all(out);
  const std::string nocol = ::testing::TempDir() + "/identify_nocol.csv";
  std::ofstream(nocol) << "t,y\n0,0.2\n0.0018,0.2\n";
  auto r = pneumarm::testing::RunPneumarm("identify " + nocol + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("no column 'u'"), std::string::npos) << r.out;
  const std::string still = ::testing::TempDir() + "/identify_still.csv";
  {
    std::ofstream s(still);
    s << "t,u,y\n";
    for (int k = 0; k < 3000; ++k) s << k * 1.8e-3 << ",0,0.225\n";
  }
  r = pneumarm::testing::RunPneumarm("identify " + still + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("no excitation"), std::string::npos) << r.out;
  r = pneumarm::testing::RunPneumarm("identify /nonexistent/log.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("/nonexistent/log.csv"), std::string::npos) << r.out;
  const std::string log = WriteModelLog("identify_model_log_bad_out.csv");
  r = pneumarm::testing::RunPneumarm("identify " + log + " --robot-out /nonexistent/dir/f.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("--robot-out"), std::string::npos) << r.out;
  // an optional unknown the piston fit does not have: refused before the fit, named
  r = pneumarm::testing::RunPneumarm("identify " + log + " --model piston --optional "
                                     "polytropic_exponent,spool_mass --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("'spool_mass'"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace pneumarm::identify

namespace pneumarm::identify {
namespace {

// a 5 s PRBS run of the shipped configured plant, written as a run log
std::string WritePlantLog(const std::string& name) {
  experiment::ExperimentSpec spec = experiment::LoadExperiment(
      std::string(PNEUMARM_SOURCE_DIR) + "/config/experiments/excitation_prbs_134.yaml");
  spec.duration_s = 5.0;
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  const std::string path = ::testing::TempDir() + "/" + name;
  io::WriteLogCsv(path, experiment::RunExperiment(spec, model));
  return path;
}

TEST(IdentifyCli, PistonModelIntoJsonProfileAndFolder) {
  const std::string log = WritePlantLog("identify_piston_log.csv");
  const fs::path out = fs::path(::testing::TempDir()) / "identify_piston_out";
  const fs::path profile = fs::path(::testing::TempDir()) / "identify_piston_profile.yaml";
  fs::remove_all(out);
  fs::remove(profile);
  const auto r =
      pneumarm::testing::RunPneumarm("identify " + log + " --model piston --json --out " +
                                     out.string() + " --robot-out " + profile.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& e = j["estimates"];
  for (const char* k :
       {"flow_gain_scale", "dead_zone_positive_fraction", "dead_zone_negative_fraction",
        "coulomb_n", "static_excess_n", "viscous_n_s_per_m", "static_n"}) {
    ASSERT_TRUE(e.contains(k)) << k;
    const double v = e[k]["value"].get<double>();
    EXPECT_LE(e[k]["ci95"][0].get<double>(), v) << k;
    EXPECT_GE(e[k]["ci95"][1].get<double>(), v) << k;
  }
  // the optional unknown tried by default (the exhaust ratio), with its decision and reason
  ASSERT_EQ(j["optional_unknowns"]["candidates"].size(), 1u);
  for (const auto& c : j["optional_unknowns"]["candidates"]) {
    EXPECT_TRUE(c["switched_on"].is_boolean()) << c;
    EXPECT_FALSE(c["reason"].get<std::string>().empty()) << c;
    EXPECT_EQ(e.contains(c["name"].get<std::string>()), c["switched_on"].get<bool>()) << c;
  }
  // started at the plant's own values, the fit stays near them
  EXPECT_NEAR(e["dead_zone_positive_fraction"]["value"].get<double>(), 0.05, 0.005);
  // no delay in the plant: within one physics step of none
  EXPECT_LE(e["loop_delay_s"]["value"].get<double>(), 0.45e-3);
  EXPECT_NEAR(j["equivalent_mass_kg"].get<double>(), 134.0, 1.0);
  EXPECT_LT(j["nrmse_y_validation"].get<double>(), 0.3);
  for (const char* f :
       {"report.json", "report.txt", "robot_profile.yaml", "piston_fit.csv", "piston_fit.png",
        "piston_diagnostics.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  // the profile is a whole one the simulator loads, the controller designed on it
  experiment::ExperimentSpec spec = experiment::LoadExperiment(
      std::string(PNEUMARM_SOURCE_DIR) + "/config/experiments/mass_134_ppva.yaml");
  experiment::ApplyRobotProfile(profile, &spec);
  EXPECT_NEAR(spec.pva.plant.flow_gain_kg_per_s_v,
              j["controller_design"]["flow_gain_kg_per_s_v"].get<double>(), 1e-8);
  // written again over its own earlier profile, refused over another file
  const std::string other = ::testing::TempDir() + "/identify_piston_users_file.yaml";
  std::ofstream(other) << "mine: 1\n";
  const auto refused = pneumarm::testing::RunPneumarm("identify " + log +
                                                      " --model piston "
                                                      "--robot-out " +
                                                      other);
  EXPECT_EQ(refused.exit_code, 2) << refused.out;
}

TEST(IdentifyCli, PistonModelRefusesALogWithoutPressuresOrMass) {
  // the linear model's log has no p1, p2
  const std::string log = WriteModelLog("identify_piston_no_pressures.csv");
  auto r = pneumarm::testing::RunPneumarm("identify " + log + " --model piston");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("no columns 'p1' and 'p2'"), std::string::npos) << r.out;
  const std::string nomass = ::testing::TempDir() + "/identify_piston_no_mass.csv";
  {
    std::ofstream s(nomass);
    s << "t,u,y,p1,p2\n";
    for (int k = 0; k < 3000; ++k) {
      s << k * 1.8e-3 << "," << ((k / 20) % 2 ? 0.5 : -0.5) << "," << 0.225 + 1e-5 * (k % 100)
        << ",385000,385000\n";
    }
  }
  r = pneumarm::testing::RunPneumarm("identify " + nomass + " --model piston");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("no column 'mE_steiner'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--mass"), std::string::npos) << r.out;
  r = pneumarm::testing::RunPneumarm("identify " + nomass + " --model nonsense");
  EXPECT_EQ(r.exit_code, 2) << r.out;
}

}  // namespace
}  // namespace pneumarm::identify
