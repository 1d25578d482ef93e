#include "pneumarm/experiment/run_key.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

namespace pneumarm::experiment {
namespace {

// the eight runs are the four mass cases times the two controllers, each once
TEST(RunKey, PaperRunsAreTheFullGrid) {
  const auto& keys = PaperRunKeys();
  ASSERT_EQ(keys.size(), 8u);
  std::set<RunKey> unique(keys.begin(), keys.end());
  EXPECT_EQ(unique.size(), 8u);
  for (const std::string& mass : PaperMassCases()) {
    for (const char* controller : {"spva", "ppva"}) {
      EXPECT_TRUE(IsPaperRun({mass, controller})) << mass << " " << controller;
    }
  }
  EXPECT_FALSE(IsPaperRun({"134", "ppva_mujoco"}));
  EXPECT_FALSE(IsPaperRun({"ppva", "134"}));
}

TEST(RunKey, OrdersByMassCaseThenController) {
  std::map<RunKey, int> runs;
  runs[{"134", "spva"}] = 1;
  runs[{"134", "ppva"}] = 2;
  runs[{"134", "spva"}] = 3;
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs.begin()->second, 2);
  EXPECT_EQ(runs.rbegin()->second, 3);
}

TEST(RunKey, Describe) {
  EXPECT_EQ(Describe({"86.5", "spva"}), "86.5 kg, SPVA");
  EXPECT_EQ(Describe({"variable", "ppva_mujoco"}), "variable mass, PPVA_MUJOCO");
  EXPECT_EQ(ControllerLabel("ppva"), "PPVA");
}

}  // namespace
}  // namespace pneumarm::experiment
