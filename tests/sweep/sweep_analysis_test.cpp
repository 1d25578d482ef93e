#include "pneumarm/sweep/sweep_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "../support/files.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::sweep {
namespace {

// a results table of `values` (one row per case: the parameter values) with every metric
// given by `metric(case values)`; the cases in `failed` carry an error instead
template <typename Metric>
ResultsTable Table(const std::string& name, const std::vector<std::string>& parameters,
                   const std::vector<std::vector<double>>& values, Metric metric,
                   const std::vector<std::size_t>& failed = {}) {
  ResultsTable t;
  t.sweep = name;
  t.total_cases = values.size();
  t.header.push_back("index");
  for (const std::string& p : parameters) t.header.push_back(p);
  for (const std::string& m : MetricColumns()) t.header.push_back(m);
  t.header.push_back("error");
  for (std::size_t i = 0; i < values.size(); ++i) {
    ResultRow row;
    row.index = i;
    char cell[40];
    for (double v : values[i]) {
      std::snprintf(cell, sizeof cell, "%.9g", v);
      row.values.push_back(cell);
    }
    const bool fails = std::find(failed.begin(), failed.end(), i) != failed.end();
    for (std::size_t m = 0; m < MetricColumns().size(); ++m) {
      row.metrics.push_back(fails ? std::nan("") : metric(values[i]));
    }
    if (fails) {
      row.failure = CaseFailure::kDiverged;
      row.error = "the simulation diverged, at t = 1 s";
    }
    t.rows.push_back(row);
  }
  return t;
}

std::vector<std::vector<double>> Samples(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::vector<double>> v;
  for (std::size_t i = 0; i < n; ++i) v.push_back({u(rng), 10.0 * u(rng), 3.0});
  return v;
}

const std::vector<std::string> kParameters = {"controller.mass_estimate_scale",
                                              "robot.pneumatics.friction.coulomb_n", "seed"};

TEST(SweepAnalysis, RanksTheParameterThatSetsTheMetricFirst) {
  // the metric is a monotone function of the second parameter only
  const ResultsTable t = Table("a", kParameters, Samples(200, 3),
                               [](const std::vector<double>& v) { return std::exp(v[1]); });
  const SweepStatistics s = AnalyseSweep(t, "a");
  ASSERT_EQ(s.varied.size(), 2u);  // the fixed seed is not a varied parameter
  ASSERT_EQ(s.sensitivities.size(), 2 * MetricColumns().size());
  for (std::size_t m = 0; m < MetricColumns().size(); ++m) {
    const Sensitivity& first = s.sensitivities[2 * m];
    const Sensitivity& second = s.sensitivities[2 * m + 1];
    EXPECT_EQ(first.metric, MetricColumns()[m]);
    EXPECT_EQ(second.metric, MetricColumns()[m]);
    EXPECT_EQ(first.parameter, kParameters[1]);
    EXPECT_NEAR(first.spearman, 1.0, 1e-12);  // a rank correlation: exp is monotone
    EXPECT_LT(std::abs(second.spearman), 0.2);
  }
}

// three varied parameters of different weight: ranked by |rho| in every metric
TEST(SweepAnalysis, RanksByTheSizeOfTheCorrelationWhateverItsSign) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::vector<double>> values;
  for (int i = 0; i < 400; ++i) values.push_back({u(rng), u(rng), u(rng)});
  const ResultsTable t =
      Table("a", {"p.a", "p.b", "p.c"}, values,
            [](const std::vector<double>& v) { return 0.2 * v[0] - 3.0 * v[1] + 1.0 * v[2]; });
  const SweepStatistics s = AnalyseSweep(t, "a");
  ASSERT_EQ(s.sensitivities.size(), 3 * MetricColumns().size());
  for (std::size_t m = 0; m < MetricColumns().size(); ++m) {
    EXPECT_EQ(s.sensitivities[3 * m].parameter, "p.b") << m;
    EXPECT_LT(s.sensitivities[3 * m].spearman, -0.8) << m;
    EXPECT_EQ(s.sensitivities[3 * m + 1].parameter, "p.c") << m;
    EXPECT_EQ(s.sensitivities[3 * m + 2].parameter, "p.a") << m;
  }
}

TEST(SweepAnalysis, ANegativeMonotoneRelationGivesMinusOne) {
  const ResultsTable t = Table("a", kParameters, Samples(50, 5),
                               [](const std::vector<double>& v) { return 1.0 / (1.0 + v[1]); });
  const SweepStatistics s = AnalyseSweep(t, "a");
  EXPECT_EQ(s.sensitivities.front().parameter, kParameters[1]);
  EXPECT_NEAR(s.sensitivities.front().spearman, -1.0, 1e-12);
}

TEST(SweepAnalysis, DistributionsLeaveFailedCasesOut) {
  std::vector<std::vector<double>> values;
  for (int i = 1; i <= 101; ++i) values.push_back({double(i), 0.0, 1.0});
  // case 100 (value 101) fails: 1..100 remain
  const ResultsTable t =
      Table("a", kParameters, values, [](const std::vector<double>& v) { return v[0]; }, {100});
  const SweepStatistics s = AnalyseSweep(t, "a");
  EXPECT_EQ(s.failed, 1u);
  const MetricDistribution& d = s.metrics.front();
  EXPECT_EQ(d.count, 100u);
  EXPECT_DOUBLE_EQ(d.mean, 50.5);
  EXPECT_DOUBLE_EQ(d.median, 50.5);
  EXPECT_DOUBLE_EQ(d.min, 1.0);
  EXPECT_DOUBLE_EQ(d.max, 100.0);
  EXPECT_NEAR(d.p05, 5.95, 1e-12);  // GSL: (n - 1) f = 4.95 between the 5th and 6th
  EXPECT_TRUE(std::isnan(d.values.back()));
}

TEST(SweepAnalysis, PairedComparisonCountsAndGivesTheWilsonInterval) {
  std::vector<std::vector<double>> values;
  for (int i = 0; i < 10; ++i) values.push_back({double(i), 1.0, 1.0});
  // the first is below the second in cases 0..6 (7 of 10)
  const ResultsTable a = Table("ppva", kParameters, values,
                               [](const std::vector<double>& v) { return v[0] < 7 ? 1.0 : 3.0; });
  const ResultsTable b =
      Table("spva", kParameters, values, [](const std::vector<double>&) { return 2.0; });
  const std::vector<PairedComparison> p = ComparePaired(a, "A", b, "B");
  ASSERT_EQ(p.size(), MetricColumns().size());
  EXPECT_EQ(p[0].pairs, 10u);
  EXPECT_EQ(p[0].first_below, 7u);
  EXPECT_DOUBLE_EQ(p[0].fraction, 0.7);
  // the Wilson score interval of 7/10 at 95 %
  EXPECT_NEAR(p[0].low95, 0.3968, 1e-4);
  EXPECT_NEAR(p[0].high95, 0.8922, 1e-4);
  EXPECT_DOUBLE_EQ(p[0].median_ratio, 0.5);
}

TEST(SweepAnalysis, PairedComparisonAllowsAColumnFixedInEachSweep) {
  std::vector<std::vector<double>> a_values = Samples(10, 1), b_values = a_values;
  for (auto& v : b_values) v[2] = 4.0;  // the fixed third column: 3 against 4
  const ResultsTable a = Table("a", kParameters, a_values, [](const auto&) { return 1.0; });
  const ResultsTable b = Table("b", kParameters, b_values, [](const auto&) { return 2.0; });
  EXPECT_EQ(ComparePaired(a, "A", b, "B")[0].first_below, 10u);
  b_values[3][2] = 5.0;  // no longer fixed in b
  const ResultsTable c = Table("c", kParameters, b_values, [](const auto&) { return 2.0; });
  EXPECT_THROW(ComparePaired(a, "A", c, "C"), InputError);
}

TEST(SweepAnalysis, PairedComparisonRefusesOtherCases) {
  const ResultsTable a = Table("a", kParameters, Samples(10, 1), [](const auto&) { return 1.0; });
  const ResultsTable b = Table("b", kParameters, Samples(10, 2), [](const auto&) { return 1.0; });
  try {
    ComparePaired(a, "dirA", b, "dirB");
    FAIL() << "other cases were compared";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dirA and dirB: case 0 differs in "
                                         "controller.mass_estimate_scale"),
              std::string::npos)
        << e.what();
  }
  const ResultsTable shorter =
      Table("c", kParameters, Samples(9, 1), [](const auto&) { return 1.0; });
  EXPECT_THROW(ComparePaired(a, "dirA", shorter, "dirC"), InputError);
}

TEST(SweepAnalysis, AnEmptyTableIsRefused) {
  const ResultsTable t = Table("a", kParameters, {}, [](const auto&) { return 1.0; });
  EXPECT_THROW(AnalyseSweep(t, "dir"), InputError);
}

TEST(SweepAnalysis, WritesOneHistogramPerMetricAndTheTables) {
  const ResultsTable a =
      Table("ppva", kParameters, Samples(40, 1), [](const std::vector<double>& v) { return v[0]; });
  const ResultsTable b = Table("spva", kParameters, Samples(40, 1),
                               [](const std::vector<double>& v) { return v[0] + 0.1; });
  const std::vector<SweepStatistics> stats = {AnalyseSweep(a, "a"), AnalyseSweep(b, "b")};
  const std::vector<PairedComparison> paired = ComparePaired(a, "a", b, "b");
  EXPECT_EQ(paired[1].first_below, 40u);
  const std::filesystem::path dir = testing::FreshTempDir("sweep_analysis_histograms");
  const auto files = WriteHistograms(dir, stats);
  ASSERT_EQ(files.size(), MetricColumns().size());
  for (const auto& f : files) {
    EXPECT_EQ(testing::ReadText(f).substr(1, 3), "PNG") << f;
  }
  const std::string text = AnalysisText(stats, paired);
  EXPECT_NE(text.find("| steady_state_avg_mm | 40 | 100.0 % |"), std::string::npos) << text;
  const auto json = AnalysisJson(stats, paired);
  EXPECT_EQ(json["paired"]["first"], "ppva");
  EXPECT_EQ(json["sweeps"][0]["varied"].size(), 2u);
}

}  // namespace
}  // namespace pneumarm::sweep
