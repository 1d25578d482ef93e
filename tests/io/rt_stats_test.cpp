// jitter statistics: nearest-rank percentiles against a sorted reference, overruns
// counted, samples beyond the capacity still reach the maximum.

#include "pneumarm/io/rt_stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace pneumarm::io {
namespace {

TEST(JitterStats, PercentilesMatchASortedReference) {
  std::mt19937_64 rng(3);
  std::exponential_distribution<double> lateness(1.0 / 20.0);
  JitterStats stats(5000, 1800.0);
  std::vector<double> all;
  for (int i = 0; i < 5000; ++i) {
    const double x = lateness(rng);
    all.push_back(x);
    stats.Add(x, i % 100 == 0);
  }
  std::sort(all.begin(), all.end());
  const JitterSummary s = stats.Summary();
  EXPECT_EQ(s.p50_us, all[2499]);  // ceil(0.5 * 5000) = 2500th value
  EXPECT_EQ(s.p99_us, all[4949]);  // ceil(0.99 * 5000) = 4950th value
  EXPECT_EQ(s.max_us, all.back());
  EXPECT_EQ(s.overruns, 50);
  EXPECT_EQ(s.samples, 5000);
  EXPECT_EQ(s.period_us, 1800.0);
}

TEST(JitterStats, BeyondTheCapacityTheMaximumAndOverrunsAreStillCounted) {
  JitterStats stats(3, 1000.0);
  stats.Add(1.0, false);
  stats.Add(2.0, false);
  stats.Add(3.0, false);
  stats.Add(500.0, true);
  const JitterSummary s = stats.Summary();
  EXPECT_EQ(s.p50_us, 2.0);
  EXPECT_EQ(s.max_us, 500.0);
  EXPECT_EQ(s.overruns, 1);
  EXPECT_EQ(s.samples, 4);
}

TEST(JitterStats, EmptyIsAllZero) {
  const JitterSummary s = JitterStats(10, 1800.0).Summary();
  EXPECT_EQ(s.samples, 0);
  EXPECT_EQ(s.p99_us, 0.0);
}

}  // namespace
}  // namespace pneumarm::io
