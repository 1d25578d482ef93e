// identify's one sequence (the command line's and the Python package's): a log of a
// known third-order model identified back, its prediction of another log beside eq. 5's
// at the same mass, the folder's files, and bad requests refused before any fit.

#include "pneumarm/identify/identify.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../support/excitation_log.hpp"
#include "../support/files.hpp"
#include "pneumarm/identify/piston_fit.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::identify {
namespace {

namespace fs = std::filesystem;

// eq. 5 at Table 1 and m_E = 134 kg (the shipped profile's values)
const control::LinearModel kModel{52.3, 28.7, 1.99};

// a log file (t, u, y; no chamber pressures) of kModel's response to `wave`
fs::path WriteModelLog(const fs::path& dir, const std::string& name,
                       const pneumarm::testing::SquareWave& wave) {
  return pneumarm::testing::WriteLinearModelLog((dir / name).string(), kModel, 3334, wave);
}

TEST(Identify, TheLinearModelOfOneLogPredictsAnotherAsEq5Does) {
  const fs::path dir = pneumarm::testing::FreshTempDir("identify_sequence");
  IdentifyRequest request;
  request.log = WriteModelLog(dir, "fit.csv", {25, 75, 0.08, -0.04});
  request.validate = WriteModelLog(dir, "other.csv", {40, 90, 0.06, -0.06});
  request.mass_kg = 134.0;  // the nominal prediction's mass
  const IdentifyInputs in = ReadIdentifyInputs(request);
  EXPECT_TRUE(in.linear);
  EXPECT_FALSE(in.piston);
  EXPECT_DOUBLE_EQ(in.validate_mass_kg, 134.0);
  const IdentifyResult r = Identify(in);
  EXPECT_NEAR(r.linear.linear.model.b0, kModel.b0, 0.01 * kModel.b0);
  EXPECT_NEAR(r.linear.linear.model.a1, kModel.a1, 0.01 * kModel.a1);
  EXPECT_NEAR(r.linear.linear.model.a2, kModel.a2, 0.01 * kModel.a2);
  // the identified model and eq. 5 of the profile at 134 kg are the same plant: they
  // predict the other log alike, and well
  const double identified = r.json["validate"]["linear"]["identified_nrmse_y"].get<double>();
  const double nominal = r.json["validate"]["linear"]["nominal_nrmse_y"].get<double>();
  EXPECT_LT(identified, 0.05);
  EXPECT_LT(nominal, 0.05);
  EXPECT_NEAR(identified, nominal, 0.01);
  EXPECT_EQ(r.json["validate"]["rows"].get<std::size_t>(), 3334u);
  EXPECT_NE(r.text.find("validation on " + request.validate.string()), std::string::npos)
      << r.text;
  // the report is the linear one's, the profile its fragment
  nlohmann::ordered_json report = r.json;
  report.erase("validate");
  EXPECT_EQ(report, ReportJson(r.linear));
  EXPECT_EQ(r.profile_text, RobotFragment(r.linear));

  const fs::path out = pneumarm::testing::FreshTempDir("identify_sequence_out");
  WriteIdentifyFolder(out, in, r);
  for (const char* f : {"report.json", "report.txt", "robot_fragment.yaml", "fit.csv"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  pneumarm::testing::ExpectPng(out / "fit.png");
  EXPECT_EQ(pneumarm::testing::ReadText(out / "report.txt"), r.text);
  EXPECT_FALSE(fs::exists(out / "piston_fit.csv"));
}

// the message ReadIdentifyInputs refuses `request` with ("" if it accepts it)
std::string Refusal(const IdentifyRequest& request) {
  try {
    ReadIdentifyInputs(request);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Identify, ABadRequestIsRefusedBeforeAnyFit) {
  const fs::path dir = pneumarm::testing::FreshTempDir("identify_sequence_bad");
  IdentifyRequest request;
  request.log = WriteModelLog(dir, "no_pressures.csv", {25, 75, 0.08, -0.04});
  EXPECT_EQ(Refusal(request), "");
  request.model = "quadratic";
  EXPECT_NE(Refusal(request).find("model: expected linear, piston or both, got 'quadratic'"),
            std::string::npos)
      << Refusal(request);
  // the piston model needs the chamber pressures this log has not
  for (const char* model : {"piston", "both"}) {
    request.model = model;
    const std::string what = Refusal(request);
    EXPECT_NE(what.find(request.log.string() + ": the log has no columns 'p1' and 'p2'"),
              std::string::npos)
        << model << ": " << what;
  }
  // the piston fit's choices with the linear model alone: refused, not ignored
  request.model = "linear";
  request.friction_from = "pressures";
  EXPECT_NE(Refusal(request).find("--friction-from: a choice of the piston model's fit"),
            std::string::npos)
      << Refusal(request);
  request.friction_from = IdentifyRequest{}.friction_from;
  request.optional = {"polytropic_exponent"};
  EXPECT_NE(Refusal(request).find("--optional: a choice of the piston model's fit"),
            std::string::npos)
      << Refusal(request);
  request.optional.clear();
  request.structure = !PistonFitOptions{}.structure;
  EXPECT_NE(Refusal(request).find("--structure: a choice of the piston model's fit"),
            std::string::npos)
      << Refusal(request);
  request.structure = PistonFitOptions{}.structure;
  EXPECT_EQ(Refusal(request), "");
  request.robot = dir / "missing_robot.yaml";
  EXPECT_NE(Refusal(request).find("missing_robot.yaml"), std::string::npos) << Refusal(request);
}

// --optional's names set the piston fit's switches: either leak tries both on every log
// (by default where the fit stays above the floor's threshold); another name is refused
// naming every one
TEST(Identify, TheOptionalNamesSetThePistonFitsSwitches) {
  PistonFitOptions options;
  EXPECT_EQ(options.optional_leaks, PistonFitOptions::Leaks::kWhereMismatched);
  ApplyOptionalRequest({"exhaust_edge_ratio", "polytropic_exponent"}, &options);
  EXPECT_TRUE(options.optional_polytropic_exponent);
  EXPECT_EQ(options.optional_leaks, PistonFitOptions::Leaks::kWhereMismatched);
  for (const char* leak : {"leak_supply_scale", "leak_exhaust_scale"}) {
    PistonFitOptions o;
    ApplyOptionalRequest({leak}, &o);
    EXPECT_EQ(o.optional_leaks, PistonFitOptions::Leaks::kAlways) << leak;
  }
  // every declared optional unknown is a name --optional takes, and the refusal of
  // another lists them all
  const std::vector<CalibrationUnknown> declared =
      PistonOptionalUnknowns(pneumatics::ActuatorParams{});
  for (const CalibrationUnknown& u : declared) {
    PistonFitOptions o;
    EXPECT_NO_THROW(ApplyOptionalRequest({u.name}, &o)) << u.name;
  }
  try {
    ApplyOptionalRequest({"leak_scale"}, &options);
    ADD_FAILURE() << "leak_scale accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'leak_scale' ("), std::string::npos) << what;
    for (const CalibrationUnknown& u : declared) {
      EXPECT_NE(what.find(u.name), std::string::npos) << u.name << ": " << what;
    }
  }
}

// --friction-from's names: every declared source is taken and names itself back, each
// source once; another name is refused naming every one
TEST(Identify, TheFrictionSourcesAreDeclaredOnceAndEachIsTaken) {
  const std::vector<FrictionSourceChoice>& sources = FrictionSources();
  for (std::size_t i = 0; i < sources.size(); ++i) {
    PistonFitOptions o;
    ASSERT_NO_THROW(ApplyFrictionSource(sources[i].name, &o)) << sources[i].name;
    EXPECT_EQ(o.friction_from, sources[i].source) << sources[i].name;
    EXPECT_EQ(FrictionSourceName(sources[i].source), sources[i].name);
    EXPECT_NE(std::string(sources[i].help), "") << sources[i].name;
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_NE(sources[i].source, sources[j].source) << sources[i].name;
      EXPECT_NE(std::string(sources[i].name), sources[j].name);
    }
  }
  // the request's default is the fit's
  EXPECT_EQ(IdentifyRequest{}.friction_from, FrictionSourceName(PistonFitOptions{}.friction_from));
  PistonFitOptions options;
  try {
    ApplyFrictionSource("pressure", &options);
    ADD_FAILURE() << "pressure accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("got 'pressure'"), std::string::npos) << what;
    for (const FrictionSourceChoice& c : sources) {
      EXPECT_NE(what.find(c.name), std::string::npos) << c.name << ": " << what;
    }
  }
}

}  // namespace
}  // namespace pneumarm::identify
