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
  failed.error = "x.yaml: a: \"bad\", really";
  return MakeTable(s, Shard{2, 2}, {ran, failed});
}

TEST(ResultsTable, RowsHoldValuesMetricsAndQuotedErrors) {
  const ResultsTable t = Example();
  EXPECT_EQ(t.header.front(), "index");
  EXPECT_EQ(t.header[1], "controller.type");
  EXPECT_EQ(t.header.back(), "error");
  ASSERT_EQ(t.lines.size(), 2u);
  EXPECT_EQ(t.lines[0], "1,spva,0.04,0.25,3,0.5,0.25,3,1,1.5,12.5,0.125,,");
  EXPECT_EQ(t.lines[1], "3,spva,0.06,0.25,3,,,,,,,,,\"x.yaml: a: \"\"bad\"\", really\"");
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
}

TEST(ResultsTable, ReadsBackWhatItWrote) {
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("results_table_roundtrip");
  const ResultsTable t = Example();
  WriteTable(dir, t);
  const ResultsTable back = ReadTable(dir);
  EXPECT_EQ(back.header, t.header);
  EXPECT_EQ(back.lines, t.lines);
  EXPECT_EQ(back.indices, t.indices);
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
  EXPECT_NE(error().find("results.csv: line 4"), std::string::npos) << error();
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
  ASSERT_EQ(back.lines.size(), 2u);
  EXPECT_EQ(back.lines, t.lines);
  EXPECT_EQ(back.indices, (std::vector<std::size_t>{0, 2}));
  EXPECT_FALSE(RowOf(back, 0).ran);
  EXPECT_TRUE(RowOf(back, 1).ran);
  EXPECT_EQ(RowOf(back, 1).cells.at(0), "2");
  EXPECT_EQ(Summary(back)["failed_indices"].dump(), "[0]");
  EXPECT_EQ(Summary(back)["metrics"]["tracking_max_mm"]["cases"], 1);
}

}  // namespace
}  // namespace pneumarm::sweep
