// The comparison's statistics on tables written by hand: the pairwise "A below B"
// fractions and their Wilson intervals are what one counts on paper, a failed rig
// drops out of every pair it is in, ties count as not below; the distributions are the
// controllers' own; the tables of other rigs are refused; the figures are drawn.

#include "pneumarm/sweep/comparison_analysis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../support/files.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::sweep {
namespace {

// a controller's table over rigs 0..n-1 (the parameter `seed` is the rig; the column
// controller.type the law): every metric the given value of its rig, the rigs in
// `failed` diverged
ControllerResults Law(const std::string& label, const std::vector<double>& values,
                      const std::vector<std::size_t>& failed = {}) {
  ControllerResults r;
  r.label = label;
  ResultsTable& t = r.table;
  t.sweep = "hand_" + label;
  t.total_cases = values.size();
  t.header = {"index", "seed", "controller.type"};
  for (const std::string& m : MetricColumns()) t.header.push_back(m);
  t.header.push_back("error");
  for (std::size_t i = 0; i < values.size(); ++i) {
    ResultRow row;
    row.index = i;
    row.values = {std::to_string(i + 1), label};
    const bool fails = std::find(failed.begin(), failed.end(), i) != failed.end();
    row.metrics.assign(MetricColumns().size(), fails ? std::nan("") : values[i]);
    if (fails) {
      row.failure = CaseFailure::kDiverged;
      row.error = "the simulation diverged";
    }
    t.rows.push_back(row);
  }
  return r;
}

// ten rigs: A is 1..10 mm; B is A + 1 on the first seven rigs and A - 1 on the last
// three; C equals A except that rig 9 diverged
const std::vector<double> kA = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
const std::vector<double> kB = {2, 3, 4, 5, 6, 7, 8, 7, 8, 9};

TEST(ComparisonAnalysis, PairwiseFractionsAreTheCountsOnPaper) {
  const ComparisonAnalysis a =
      AnalyseComparison({Law("A", kA), Law("B", kB), Law("C", kA, {9})});
  ASSERT_EQ(a.labels, (std::vector<std::string>{"A", "B", "C"}));
  // every ordered pair on every metric
  EXPECT_EQ(a.pairwise.size(), 6 * MetricColumns().size());

  // A below B on 7 of 10 rigs; the 95 % Wilson score interval of 7/10 is
  // [0.3968, 0.8922] (centre (p + z^2/2n)/(1 + z^2/n), z = 1.96)
  const PairedComparison& ab = FractionOf(a, "A", "B", "tracking_max_mm").comparison;
  EXPECT_EQ(ab.pairs, 10u);
  EXPECT_EQ(ab.first_below, 7u);
  EXPECT_DOUBLE_EQ(ab.fraction, 0.7);
  EXPECT_NEAR(ab.low95, 0.3968, 1e-4);
  EXPECT_NEAR(ab.high95, 0.8922, 1e-4);
  // B below A on the other 3: [0.1078, 0.6032], the mirror image
  const PairedComparison& ba = FractionOf(a, "B", "A", "tracking_max_mm").comparison;
  EXPECT_EQ(ba.first_below, 3u);
  EXPECT_NEAR(ba.low95, 1.0 - ab.high95, 1e-12);
  EXPECT_NEAR(ba.high95, 1.0 - ab.low95, 1e-12);

  // A against C: rig 9 drops out, the other nine are ties (not below): 0 of 9, whose
  // Wilson interval is [0, z^2/n / (1 + z^2/n)] = [0, 0.2992]
  for (const auto& [first, second] : {std::pair{"A", "C"}, std::pair{"C", "A"}}) {
    const PairedComparison& c = FractionOf(a, first, second, "chattering_v_per_s").comparison;
    EXPECT_EQ(c.pairs, 9u);
    EXPECT_EQ(c.first_below, 0u);
    EXPECT_NEAR(c.low95, 0.0, 1e-12);
    EXPECT_NEAR(c.high95, 0.2992, 1e-4);
  }
  // B below C: rigs 0-6 are A + 1 (not below), rigs 7 and 8 are A - 1: 2 of 9
  const PairedComparison& bc = FractionOf(a, "B", "C", "tracking_avg_mm").comparison;
  EXPECT_EQ(bc.pairs, 9u);
  EXPECT_EQ(bc.first_below, 2u);

  // the distributions: A's median 5.5 over 10, C's 5 over 9 (one failed)
  EXPECT_DOUBLE_EQ(a.statistics[0].metrics[0].median, 5.5);
  EXPECT_EQ(a.statistics[2].failed, 1u);
  EXPECT_EQ(a.statistics[2].metrics[0].count, 9u);
  EXPECT_DOUBLE_EQ(a.statistics[2].metrics[0].median, 5.0);

  // the CSV rows say the same
  const std::string csv = PairwiseCsv(a);
  EXPECT_NE(csv.find("tracking_max_mm,A,B,10,7,0.7,"), std::string::npos) << csv;
  EXPECT_NE(DistributionsCsv(a).find("C,tracking_max_mm,9,1,"), std::string::npos);
  const std::string md = ComparisonMarkdown(a);
  // the tracking maximum's matrix: row B, column A is B below A
  EXPECT_NE(md.find("| B | 0.3 [0.108, 0.603] |"), std::string::npos) << md;
}

TEST(ComparisonAnalysis, TablesOfOtherRigsAreRefused) {
  ControllerResults other = Law("B", kB);
  other.table.rows[3].values[0] = "99";  // another rig in case 3
  EXPECT_THROW(AnalyseComparison({Law("A", kA), other}), InputError);
  EXPECT_THROW(AnalyseComparison({Law("A", kA), Law("B", {1, 2, 3})}), InputError);
}

TEST(ComparisonAnalysis, BoxPlotsAndTracesAreDrawn) {
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("comparison_figures");
  const ComparisonAnalysis a = AnalyseComparison({Law("A", kA), Law("B", kB, {2})});
  const std::vector<std::filesystem::path> boxes = WriteBoxPlots(dir, a);
  ASSERT_EQ(boxes.size(), ComparedMetrics().size());
  // a box plot is a sparse figure: some 12 kB
  for (const std::filesystem::path& png : boxes) pneumarm::testing::ExpectPng(png, 8000);
  std::vector<double> t, e;
  for (int i = 0; i < 100; ++i) {
    t.push_back(0.01 * i);
    e.push_back(std::sin(0.1 * i));
  }
  WriteErrorTraces(dir / "traces.png", "two laws", {{"A", t, e}, {"B", t, e}});
  pneumarm::testing::ExpectPng(dir / "traces.png");
}

}  // namespace
}  // namespace pneumarm::sweep
