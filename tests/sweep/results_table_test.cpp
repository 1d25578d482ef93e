// results.csv and summary.json: one row per case in index order, errors quoted (a
// message of several lines keeps them), the summary computed from the cells, read back
// as written.

#include "pneumarm/sweep/results_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "pneumarm/input_error.hpp"
#include "../support/files.hpp"

namespace pneumarm::sweep {
namespace {

// each row's record of results.csv
std::vector<std::string> Lines(const ResultsTable& t) {
  std::vector<std::string> lines;
  for (const ResultRow& row : t.rows) lines.push_back(RowText(row));
  return lines;
}

const std::string kSweeps = std::string(PNEUMARM_SOURCE_DIR) + "/config/sweeps/";

// two made-up results of the smoke sweep: case 1 ran, case 3 failed
ResultsTable Example() {
  const SweepSpec s = LoadSweep(kSweeps + "smoke.yaml");
  CaseResult ran;
  ran.index = 1;
  ran.ok = true;
  ran.metrics.steady_state_max_mm = 0.5;
  ran.metrics.steady_state_avg_mm = 0.25;
  ran.metrics.tracking_max_mm = 3.0;
  ran.metrics.tracking_avg_mm = 1.0;
  ran.metrics.tracking_rms_mm = 1.5;
  ran.metrics.chattering_v_per_s = 12.5;
  ran.metrics.u_power_share_above_10hz = 0.125;
  ran.metrics.u_max_abs_v = std::nan("");
  CaseResult failed;
  failed.index = 3;
  failed.failure = CaseFailure::kInput;
  failed.error = "x.yaml: a: \"bad\", really";
  return MakeTable(s, Shard{2, 2}, {ran, failed});
}

TEST(ResultsTable, RowsHoldValuesMetricsAndQuotedErrors) {
  const ResultsTable t = Example();
  EXPECT_EQ(t.header.front(), "index");
  EXPECT_EQ(t.header[1], "controller.type");
  EXPECT_EQ(t.header.back(), "error");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(RowText(t.rows[0]), "1,spva,0.04,0.25,3,0.5,0.25,3,1,1.5,12.5,0.125,,");
  EXPECT_EQ(RowText(t.rows[1]), "3,spva,0.06,0.25,3,,,,,,,,,\"x.yaml: a: \"\"bad\"\", really\"");
  EXPECT_EQ(t.rows[1].failure, CaseFailure::kInput);
}

TEST(ResultsTable, SummaryCountsAndStatistics) {
  const nlohmann::ordered_json j = Summary(Example());
  EXPECT_EQ(j["sweep"], "smoke");
  EXPECT_EQ(j["cases_total"], 8);
  EXPECT_EQ(j["cases"], 2);
  EXPECT_EQ(j["completed"], 1);
  EXPECT_EQ(j["failed"], 1);
  EXPECT_EQ(j["failed_indices"], nlohmann::ordered_json::array({3}));
  EXPECT_EQ(j["shard"]["index"], 2);
  EXPECT_EQ(j["metrics"]["tracking_max_mm"]["max"], 3.0);
  EXPECT_EQ(j["metrics"]["tracking_max_mm"]["cases"], 1);
  EXPECT_TRUE(j["metrics"]["u_max_abs_v"]["mean"].is_null());
  ASSERT_EQ(j["rows"].size(), 2u);
  EXPECT_EQ(j["rows"][1]["index"], 3);
  EXPECT_EQ(j["rows"][1]["failure"], "input");
  EXPECT_EQ(j["rows"][0]["row_hash"].get<std::string>().size(), 16u);
}

TEST(ResultsTable, ReadsBackWhatItWrote) {
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("results_table_roundtrip");
  const ResultsTable t = Example();
  WriteTable(dir, t);
  const ResultsTable back = ReadTable(dir);
  EXPECT_EQ(back.header, t.header);
  EXPECT_EQ(Lines(back), Lines(t));
  EXPECT_EQ(back.rows[1].failure, CaseFailure::kInput);
  EXPECT_EQ(back.hash, t.hash);
  EXPECT_EQ(back.shard.index, 2u);
  EXPECT_EQ(back.shard.count, 2u);
  const std::filesystem::path again = pneumarm::testing::FreshTempDir("results_table_roundtrip_again");
  WriteTable(again, back);
  EXPECT_EQ(pneumarm::testing::ReadText(again / "results.csv"), pneumarm::testing::ReadText(dir / "results.csv"));
  EXPECT_EQ(pneumarm::testing::ReadText(again / "summary.json"), pneumarm::testing::ReadText(dir / "summary.json"));
}

TEST(ResultsTable, BrokenFoldersAreRefusedByFile) {
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("results_table_broken");
  const auto error = [&] {
    try {
      ReadTable(dir);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error().find("summary.json: no such sweep summary"), std::string::npos) << error();
  WriteTable(dir, Example());
  std::ofstream(dir / "summary.json") << "{\"sweep\": 1}";
  EXPECT_NE(error().find("summary.json: not a sweep summary"), std::string::npos) << error();
  WriteTable(dir, Example());
  std::ofstream(dir / "results.csv", std::ios::app) << "7,short\n";
  EXPECT_NE(error().find("results.csv: 3 rows, but"), std::string::npos) << error();
}

// rewrites results.csv of `dir` with `from` replaced by `to` (once)
void EditResults(const std::filesystem::path& dir, const std::string& from, const std::string& to) {
  std::string text = pneumarm::testing::ReadText(dir / "results.csv");
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, from.size(), to);
  std::ofstream(dir / "results.csv", std::ios::trunc) << text;
}

std::string ReadError(const std::filesystem::path& dir) {
  try {
    ReadTable(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ResultsTable, AnEditedRowIsRefusedNamingItsLineAndCase) {
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("results_table_edited");
  WriteTable(dir, Example());
  EditResults(dir, "1,spva,0.04", "1,ppva,0.04");
  const std::string e = ReadError(dir);
  EXPECT_NE(e.find("results.csv: line 2 (case 1): the row is not the one the run wrote"),
            std::string::npos) << e;
  // a row moved to another case's index
  WriteTable(dir, Example());
  EditResults(dir, "3,spva,0.06", "5,spva,0.06");
  EXPECT_NE(ReadError(dir).find("line 3 (case 5): the row is not the one the run wrote for case 3"),
            std::string::npos) << ReadError(dir);
  // an edited metric
  WriteTable(dir, Example());
  EditResults(dir, ",12.5,", ",11.5,");
  EXPECT_NE(ReadError(dir).find("(case 1): the row is not the one"), std::string::npos);
}

TEST(ResultsTable, ANonFiniteOrNonNumericCellIsRefusedNamingRowAndColumn) {
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("results_table_nonfinite");
  for (const std::string bad : {"nan", "inf", "-inf", "abc"}) {
    WriteTable(dir, Example());
    EditResults(dir, ",12.5,", "," + bad + ",");
    const std::string e = ReadError(dir);
    EXPECT_NE(e.find("line 2 (case 1): column chattering_v_per_s: '" + bad +
                     "' is not a finite number"),
              std::string::npos) << e;
  }
  // a numeric key's column (the schema's dead_zone_fraction is a number)
  WriteTable(dir, Example());
  EditResults(dir, "3,spva,0.06", "3,spva,abc");
  const std::string e = ReadError(dir);
  EXPECT_NE(e.find("line 3 (case 3): column robot.pneumatics.valve.dead_zone_fraction: 'abc' is "
                   "not a finite number, and the key is numeric"),
            std::string::npos) << e;
  // a failed case holding a metric
  WriteTable(dir, Example());
  EditResults(dir, "3,spva,0.06,0.25,3,,", "3,spva,0.06,0.25,3,1,");
  EXPECT_NE(ReadError(dir).find("a failed case has no metrics"), std::string::npos)
      << ReadError(dir);
}

TEST(ResultsTable, AnInfiniteMetricIsAFailedCaseNeverAveraged) {
  // the runner's rule (sweep_runner.cpp): an infinite metric fails its case
  CaseResult r;
  r.index = 0;
  r.failure = CaseFailure::kNonFinite;
  r.error = "metric tracking_max_mm is infinite: not averaged";
  const SweepSpec s = LoadSweep(kSweeps + "smoke.yaml");
  const nlohmann::ordered_json j = Summary(MakeTable(s, Shard{}, {r}));
  EXPECT_EQ(j["failed"], 1);
  EXPECT_EQ(j["rows"][0]["failure"], "non_finite");
  EXPECT_EQ(j["metrics"]["tracking_max_mm"]["cases"], 0);
}

TEST(ResultsTable, AnErrorOfSeveralLinesReadsBackAsOneRow) {
  // a MuJoCo compiler message is several lines; its row must stay one case
  const SweepSpec s = LoadSweep(kSweeps + "smoke.yaml");
  CaseResult failed;
  failed.index = 0;
  failed.error = "model.xml: Error: unknown attribute\nElement 'joint', line 7, \"q\"";
  CaseResult ran;
  ran.index = 2;
  ran.ok = true;
  ran.metrics.tracking_max_mm = 3.0;
  const ResultsTable t = MakeTable(s, Shard{1, 1}, {failed, ran});
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("results_table_multiline");
  WriteTable(dir, t);
  const ResultsTable back = ReadTable(dir);
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_EQ(Lines(back), Lines(t));
  EXPECT_FALSE(back.rows[0].ran());
  EXPECT_TRUE(back.rows[1].ran());
  EXPECT_EQ(back.rows[1].index, 2u);
  EXPECT_EQ(Summary(back)["failed_indices"].dump(), "[0]");
  EXPECT_EQ(Summary(back)["metrics"]["tracking_max_mm"]["cases"], 1);
}

}  // namespace
}  // namespace pneumarm::sweep
