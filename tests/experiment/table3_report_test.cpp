#include "pneumarm/experiment/table3_report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../support/files.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::experiment {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const fs::path kPaperCsv = fs::path(PNEUMARM_SOURCE_DIR) / kPaperTable3RelativePath;

using pneumarm::testing::ReadText;

// our metrics set to the paper's numbers (scaled), chattering given per run
MetricsByRun FromPaper(const PaperTable3& paper, double scale) {
  MetricsByRun runs;
  double chattering = 10.0;
  for (const PaperTable3Row& row : paper.rows) {
    RunMetrics m;
    m.steady_state_max_mm = scale * row.steady_state_max_mm;
    m.steady_state_avg_mm = scale * row.steady_state_avg_mm;
    m.tracking_max_mm = scale * row.tracking_max_mm;
    m.tracking_avg_mm = scale * row.tracking_avg_mm;
    // SPVA chatters twice as much as PPVA everywhere
    m.chattering_v_per_s = row.key.controller == "spva" ? 2.0 * chattering : chattering;
    chattering += 1.0;
    runs[row.key] = m;
  }
  return runs;
}

TEST(Table3Report, LoadsThePapersTable) {
  const PaperTable3 paper = LoadPaperTable3(kPaperCsv);
  ASSERT_EQ(paper.rows.size(), 8u);
  // the file's order is the paper's, which PaperRunKeys() repeats
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(paper.rows[i].key, PaperRunKeys()[i]);
  const PaperTable3Row* row = paper.Find({"180.5", "ppva"});
  ASSERT_NE(row, nullptr);
  EXPECT_DOUBLE_EQ(row->steady_state_max_mm, 0.24);
  EXPECT_DOUBLE_EQ(row->steady_state_avg_mm, 0.15);
  EXPECT_DOUBLE_EQ(row->tracking_max_mm, 3.98);
  EXPECT_DOUBLE_EQ(row->tracking_avg_mm, 3.37);
  EXPECT_EQ(paper.Find({"134", "ppva_mujoco"}), nullptr);
}

TEST(Table3Report, RejectsBadTables) {
  const fs::path dir = pneumarm::testing::FreshTempDir("pneumarm_table3_bad");
  const std::string good = ReadText(kPaperCsv);
  auto expect_error = [&](const std::string& text, const std::string& fragment) {
    const fs::path file = dir / "t.csv";
    std::ofstream(file) << text;
    try {
      LoadPaperTable3(file);
      ADD_FAILURE() << "no error for: " << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  expect_error(replace("0.24,0.15", "0.24,abc"), "steady_state_avg_mm");
  expect_error(replace("0.24,0.15", "0.24,-1"), "non-negative");
  expect_error(replace("180.5,ppva", "181,ppva"), "not a run of Table 3");
  expect_error(replace("180.5,ppva,0.24,0.15,3.98,3.37\n", ""), "180.5 kg, PPVA is missing");
  expect_error(replace("180.5,ppva", "180.5,spva"), "repeats");
  expect_error(replace("tracking_avg_mm", "tracking_mean_mm"), "line 2: expected the header");
  expect_error(replace(",3.37", ""), "expected 6");
  EXPECT_THROW(LoadPaperTable3(dir / "missing.csv"), InputError);
  fs::remove_all(dir);
}

TEST(Table3Report, WritesCsvAndJsonInThePapersOrder) {
  const PaperTable3 paper = LoadPaperTable3(kPaperCsv);
  MetricsByRun ours = FromPaper(paper, 0.5);
  ours[{"134", "spva"}].steady_state_max_mm = std::nan("");
  const fs::path dir = pneumarm::testing::FreshTempDir("pneumarm_table3_write");
  WriteTable3(dir, ours);

  std::ifstream json_in(dir / "table3.json");
  const Json json = Json::parse(json_in);
  ASSERT_EQ(json.size(), 8u);
  EXPECT_EQ(json[0]["mass_case"], "variable");
  EXPECT_EQ(json[0]["controller"], "ppva");
  EXPECT_EQ(json[2]["mass_case"], 86.5);
  EXPECT_TRUE(json[4]["mass_case"].is_number_integer());
  EXPECT_EQ(json[4]["mass_case"], 134);
  EXPECT_DOUBLE_EQ(json[6]["steady_state_max_mm"].get<double>(), 0.12);
  EXPECT_TRUE(json[5]["steady_state_max_mm"].is_null());
  std::vector<std::string> keys;
  for (const auto& item : json[0].items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"mass_case", "controller", "steady_state_max_mm",
                                            "steady_state_avg_mm", "tracking_max_mm",
                                            "tracking_avg_mm", "chattering_v_per_s"}));

  std::istringstream csv(ReadText(dir / "table3.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "mass_case,controller,steady_state_max_mm,steady_state_avg_mm,tracking_max_mm,"
            "tracking_avg_mm,chattering_v_per_s");
  std::getline(csv, line);
  EXPECT_EQ(line, "variable,ppva,0.365,0.105,3.975,2.625,10");
  for (int i = 0; i < 5; ++i) std::getline(csv, line);
  EXPECT_EQ(line, "134,spva,,0.13,2.76,2.315,30");
  // nothing but the eight rows and the header, and no temporary left behind
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 2);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);

  ours[{"134", "ppva_mujoco"}] = RunMetrics{};
  EXPECT_THROW(WriteTable3(dir, ours), InputError);
  fs::remove_all(dir);
}

// on the paper's own numbers every tabulated claim holds: a check of the definitions
TEST(Table3Report, ClaimsHoldOnThePapersNumbers) {
  const PaperTable3 paper = LoadPaperTable3(kPaperCsv);
  const auto claims = CheckPaperClaims(FromPaper(paper, 1.0), paper);
  ASSERT_EQ(claims.size(), 5u);
  for (const ClaimCheck& c : claims) {
    ASSERT_TRUE(c.ours.has_value()) << c.claim;
    EXPECT_TRUE(*c.ours) << c.claim << ": " << c.detail;
    // the paper tabulates no chattering
    const bool chattering = c.claim.find("chatters") != std::string::npos;
    EXPECT_EQ(c.paper.has_value(), !chattering) << c.claim;
    if (c.paper) {
      EXPECT_TRUE(*c.paper) << c.claim;
    }
  }
}

TEST(Table3Report, ClaimsMissWhenTheNumbersSayOtherwise) {
  const PaperTable3 paper = LoadPaperTable3(kPaperCsv);
  MetricsByRun ours = FromPaper(paper, 1.0);
  // PPVA worse in steady state at 180.5 kg, PPVA chattering more at 86.5 kg, and 134 kg
  // tracking 30 % apart (beyond the 25 % of "nearly the same")
  ours[{"180.5", "ppva"}].steady_state_avg_mm = 0.41;
  ours[{"86.5", "ppva"}].chattering_v_per_s = 1000.0;
  ours[{"134", "ppva"}].tracking_max_mm = 0.7 * ours[{"134", "spva"}].tracking_max_mm;
  ours.erase({"variable", "spva"});
  const auto claims = CheckPaperClaims(ours, paper);
  EXPECT_EQ(claims[0].ours, false);
  EXPECT_FALSE(claims[1].ours.has_value());  // a run is missing
  EXPECT_EQ(claims[2].ours, false);
  EXPECT_FALSE(claims[3].ours.has_value());
  EXPECT_EQ(claims[4].ours, false);
  EXPECT_NE(claims[4].detail.find("30 % (tracking_max_mm)"), std::string::npos) << claims[4].detail;
  // 24 % apart is still "nearly the same"
  ours[{"134", "ppva"}].tracking_max_mm = 0.76 * ours[{"134", "spva"}].tracking_max_mm;
  EXPECT_EQ(CheckPaperClaims(ours, paper)[4].ours, true);
}

TEST(Table3Report, TextReportPutsOursBesideThePapers) {
  const PaperTable3 paper = LoadPaperTable3(kPaperCsv);
  MetricsByRun ours = FromPaper(paper, 2.0);
  ours.erase({"86.5", "spva"});
  ours[{"180.5", "ppva"}].steady_state_avg_mm = 1.0;
  const std::string text = FormatTable3Report(ours, paper);
  // 180.5 kg PPVA: ours twice the paper's
  EXPECT_NE(text.find("0.48 / 0.24"), std::string::npos) << text;
  EXPECT_NE(text.find("7.96 / 3.98"), std::string::npos) << text;
  // the missing run shows the paper alone
  EXPECT_NE(text.find("- / 6.72"), std::string::npos) << text;
  // PPVA's 1.0 mm against SPVA's 0.8 mm at 180.5 kg; the chattering at 86.5 kg untold
  EXPECT_NE(text.find("MISS (paper PASS)  PPVA steady-state error below SPVA's at 180.5 kg"),
            std::string::npos) << text;
  EXPECT_NE(text.find("n/a  (paper n/a )  SPVA chatters more than PPVA at 86.5 kg"),
            std::string::npos) << text;
}

TEST(Table3Report, TextReportSplitsTheSteadyStateAndGivesTheCreepRate) {
  const PaperTable3 paper = LoadPaperTable3(kPaperCsv);
  MetricsByRun ours = FromPaper(paper, 1.0);
  RunMetrics& m = ours[{"86.5", "ppva"}];
  m.starting_plateau_max_mm = 0.125;
  m.starting_plateau_avg_mm = 0.0624;
  m.after_move_steady_state_max_mm = 0.875;
  m.after_move_steady_state_avg_mm = 0.6876;
  m.creep_rate_mm_per_s = 0.01876;
  ours[{"134", "spva"}].creep_rate_mm_per_s = std::nan("");
  const std::string text = FormatTable3Report(ours, paper);
  EXPECT_NE(text.find("start max start avg after max after avg  creep mm/s"), std::string::npos)
      << text;
  EXPECT_NE(text.find("86.5      PPVA      0.125     0.062     0.875     0.688      0.0188"),
            std::string::npos)
      << text;
  // an undefined creep rate (no plateau after a move) shows as '-'
  EXPECT_NE(text.find("          -\n"), std::string::npos) << text;
  MetricsByRun rig = ours;
  rig[{"86.5", "ppva"}].after_move_steady_state_avg_mm = 2.5;
  rig[{"86.5", "ppva"}].creep_rate_mm_per_s = 0.05;
  const std::string both =
      FormatProfileComparison(ours, rig, paper, {{"134", "ppva"}, {"134", "spva"}}, "rig");
  EXPECT_NE(both.find("After-move steady state, mean |e| [mm], and creep rate [mm/s], nominal / rig"),
            std::string::npos)
      << both;
  EXPECT_NE(both.find("86.5       PPVA  0.688 / 2.500        0.0188 / 0.0500"), std::string::npos)
      << both;
}

TEST(Table3Report, ProfileComparisonMarksTheCalibrationRowsAndScoresTheOthers) {
  const PaperTable3 paper = LoadPaperTable3(kPaperCsv);
  const MetricsByRun nominal = FromPaper(paper, 0.5);  // every figure half the paper's
  MetricsByRun rig = FromPaper(paper, 1.1);            // 10 % high
  // the calibration rows do not count: make them far off
  rig[{"134", "ppva"}].tracking_max_mm = 100.0;
  rig[{"180.5", "spva"}].tracking_avg_mm = 1.5 * 4.73;  // one held-out row 50 % high
  rig[{"86.5", "ppva"}].u_max_abs_v = 4.2;
  const std::string text =
      FormatProfileComparison(nominal, rig, paper, {{"134", "ppva"}, {"134", "spva"}}, "rig");
  EXPECT_NE(text.find("134 *"), std::string::npos) << text;
  EXPECT_NE(text.find("2.71 / 100.00 / 5.42"), std::string::npos) << text;
  // held-out: nominal 50 % in every column; the rig 10 %, tracking mean (5 x 10 + 50) / 6
  EXPECT_NE(text.find("nominal     steady_state_max_mm 50 % (50 %)"), std::string::npos) << text;
  EXPECT_NE(text.find("tracking_max_mm 10 % (10 %)  tracking_avg_mm 17 % (50 %)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("within 30 %: 5 of 6"), std::string::npos) << text;
  EXPECT_NE(text.find("within a factor of 2: 6 of 6"), std::string::npos) << text;
  // at 86.5 kg FromPaper gives SPVA 26 V/s, PPVA 12 V/s; the rig's largest |u|
  EXPECT_NE(text.find("max |u| 4.20 V"), std::string::npos) << text;
  EXPECT_NE(text.find("2.17; max |u|"), std::string::npos) << text;
}

TEST(Table3Report, ExtraRunsCarryTheirFullMetrics) {
  const fs::path dir = pneumarm::testing::FreshTempDir("pneumarm_table3_extra");
  RunMetrics m;
  m.tracking_rms_mm = 1.25;
  m.steady_state_max_mm = std::nan("");
  WriteExtraRuns(dir / "extra_runs.json", {{{"variable", "ppva_mujoco"}, m}});
  std::ifstream in(dir / "extra_runs.json");
  const Json json = Json::parse(in);
  ASSERT_EQ(json.size(), 1u);
  EXPECT_EQ(json[0]["mass_case"], "variable");
  EXPECT_EQ(json[0]["controller"], "ppva_mujoco");
  EXPECT_DOUBLE_EQ(json[0]["tracking_rms_mm"].get<double>(), 1.25);
  EXPECT_TRUE(json[0]["steady_state_max_mm"].is_null());
  EXPECT_TRUE(json[0]["segments"].is_array());
  fs::remove_all(dir);
}

TEST(Table3Report, MassCaseJsonSpelling) {
  EXPECT_EQ(MassCaseJson("86.5"), 86.5);
  EXPECT_EQ(MassCaseJson("180.5"), 180.5);
  EXPECT_EQ(MassCaseJson("134").dump(), "134");
  EXPECT_EQ(MassCaseJson("variable"), "variable");
  EXPECT_EQ(MassCaseJson("134kg"), "134kg");
}


// the sample standard deviation (n - 1) of known values; undefined figures left out
TEST(Table3OverSeeds, SpreadIsTheSampleMeanAndDeviation) {
  const SeedSpread s = SpreadOf({1.0, 2.0, 3.0, 4.0, NAN});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.sd, std::sqrt(5.0 / 3.0), 1e-15);
  const SeedSpread one = SpreadOf({0.7});
  EXPECT_EQ(one.n, 1u);
  EXPECT_DOUBLE_EQ(one.mean, 0.7);
  EXPECT_TRUE(std::isnan(one.sd));
  EXPECT_EQ(SpreadOf({NAN}).n, 0u);
}

// three seeds: the paper's numbers scaled by 0.9, 1.0 and 1.1 give the paper's as the
// mean and 0.1 of it as the deviation; the claims are counted per seed
TEST(Table3OverSeeds, MeanAndDeviationBesideThePapersAndClaimsCountedPerSeed) {
  const PaperTable3 paper = LoadPaperTable3(kPaperCsv);
  MetricsBySeed runs = {FromPaper(paper, 0.9), FromPaper(paper, 1.0), FromPaper(paper, 1.1)};
  // at the third seed PPVA's 180.5 kg steady state rises above SPVA's
  runs[2][{"180.5", "ppva"}].steady_state_avg_mm = 1.0;
  const std::vector<std::uint64_t> seeds = {1, 2, 3};
  const RunKey key{"134", "ppva"};
  const std::vector<double> values = FigureOverSeeds(runs, key, "tracking_max_mm");
  ASSERT_EQ(values.size(), 3u);
  EXPECT_DOUBLE_EQ(values[1], 5.42);
  EXPECT_THROW(FigureOverSeeds(runs, key, "no_such_figure"), InputError);

  const Json j = Table3OverSeedsJson(runs, seeds, paper);
  EXPECT_EQ(j.at("seeds").size(), 3u);
  ASSERT_EQ(j.at("rows").size(), 8u);
  const Json& row = j.at("rows").at(4);  // 134 kg PPVA in the paper's order
  EXPECT_EQ(row.at("mass_case"), 134);
  EXPECT_EQ(row.at("controller"), "ppva");
  EXPECT_NEAR(row.at("tracking_max_mm").at("mean").get<double>(), 5.42, 1e-12);
  EXPECT_NEAR(row.at("tracking_max_mm").at("sd").get<double>(), 0.542, 1e-12);
  EXPECT_EQ(row.at("tracking_max_mm").at("paper").get<double>(), 5.42);
  EXPECT_EQ(row.at("tracking_max_mm").at("n"), 3);
  EXPECT_FALSE(row.at("chattering_v_per_s").contains("paper"));
  const Json& claim = j.at("claims").at(0);  // 180.5 kg steady state
  EXPECT_EQ(claim.at("holds"), 2);
  EXPECT_EQ(claim.at("seeds"), 3);
  EXPECT_EQ(claim.at("paper"), true);

  const std::string text = FormatTable3OverSeeds(runs, seeds, paper);
  EXPECT_NE(text.find("5.42 +- 0.54 / 5.42"), std::string::npos) << text;
  EXPECT_NE(text.find(" 2 of 3  (paper PASS)  PPVA steady-state error below SPVA's at 180.5"),
            std::string::npos)
      << text;

  // the means, max |u| the largest
  runs[0][key].u_max_abs_v = 0.3;
  runs[1][key].u_max_abs_v = 0.5;
  runs[2][key].u_max_abs_v = 0.4;
  const MetricsByRun mean = MeanOverSeeds(runs);
  EXPECT_NEAR(mean.at(key).steady_state_avg_mm, 0.24, 1e-12);
  EXPECT_EQ(mean.at(key).u_max_abs_v, 0.5);

  const fs::path dir = pneumarm::testing::FreshTempDir("pneumarm_table3_seeds");
  WriteTable3OverSeeds(dir, runs, seeds, paper);
  EXPECT_EQ(Json::parse(ReadText(dir / "table3_seeds.json")),
            Table3OverSeedsJson(runs, seeds, paper));
  const std::string csv = ReadText(dir / "table3_seeds.csv");
  EXPECT_EQ(csv.rfind("mass_case,controller,steady_state_max_mm_mean,steady_state_max_mm_sd,", 0),
            0u)
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
}

}  // namespace
}  // namespace pneumarm::experiment
