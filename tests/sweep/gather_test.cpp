// Gathering shards: the merged table is the unsharded one byte for byte; shards of
// another sweep, repeated or missing slices are refused by folder.

#include "pneumarm/sweep/gather.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "pneumarm/input_error.hpp"
#include "../support/files.hpp"

namespace pneumarm::sweep {
namespace {

const std::string kSweeps = std::string(PNEUMARM_SOURCE_DIR) + "/config/sweeps/";

// made-up results (gathering does not look at the physics): case i ran, odd ones
// with tracking error i mm, multiples of 5 failed
std::vector<CaseResult> Results(const std::vector<std::size_t>& indices) {
  std::vector<CaseResult> r;
  for (const std::size_t i : indices) {
    CaseResult c;
    c.index = i;
    c.ok = i % 5 != 0;
    c.metrics.tracking_max_mm = static_cast<double>(i) + 0.1;
    if (!c.ok) c.error = "case " + std::to_string(i) + " failed";
    if (!c.ok) c.failure = CaseFailure::kInput;
    c.spec_hash = "spec of case " + std::to_string(i);
    r.push_back(c);
  }
  return r;
}

// writes shard k/n of `sweep` into a fresh folder
std::filesystem::path WriteShard(const SweepSpec& sweep, std::size_t k, std::size_t n,
                                 const std::string& tag) {
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("gather_" + tag + std::to_string(k) + "of" +
                                             std::to_string(n));
  WriteTable(dir, MakeTable(sweep, Shard{k, n}, Results(ShardCases(sweep.cases.size(), {k, n}))));
  return dir;
}

std::string ErrorOf(const std::vector<std::filesystem::path>& dirs) {
  try {
    GatherShards(dirs);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "gathered";
  return "";
}

TEST(Gather, ShardsMergeIntoTheUnshardedTable) {
  const SweepSpec s = LoadSweep(kSweeps + "smoke.yaml");
  const std::filesystem::path whole = pneumarm::testing::FreshTempDir("gather_whole");
  WriteTable(whole, MakeTable(s, Shard{}, Results(ShardCases(8, Shard{}))));
  const std::filesystem::path merged = pneumarm::testing::FreshTempDir("gather_merged");
  // given in any order
  WriteTable(merged, GatherShards({WriteShard(s, 3, 3, "m"), WriteShard(s, 1, 3, "m"),
                                   WriteShard(s, 2, 3, "m")}));
  EXPECT_EQ(pneumarm::testing::ReadText(merged / "results.csv"), pneumarm::testing::ReadText(whole / "results.csv"));
  EXPECT_EQ(pneumarm::testing::ReadText(merged / "summary.json"), pneumarm::testing::ReadText(whole / "summary.json"));
  EXPECT_NE(pneumarm::testing::ReadText(merged / "results.csv").find("\n5,"), std::string::npos);
}

TEST(Gather, RefusesMissingRepeatedAndForeignShards) {
  const SweepSpec s = LoadSweep(kSweeps + "smoke.yaml");
  const auto one = WriteShard(s, 1, 3, "r");
  const auto two = WriteShard(s, 2, 3, "r");
  const auto three = WriteShard(s, 3, 3, "r");
  EXPECT_NE(ErrorOf({one, three}).find("shards 2 of 3"), std::string::npos) << ErrorOf({one, three});
  const std::string repeated = ErrorOf({one, two, three, two});
  EXPECT_NE(repeated.find("same slice"), std::string::npos) << repeated;
  EXPECT_NE(ErrorOf({one, WriteShard(s, 2, 4, "r")}).find("other slices"), std::string::npos);

  // another sweep: the same base with other values
  const std::filesystem::path other_file =
      std::filesystem::path(::testing::TempDir()) / "gather_other.yaml";
  std::ofstream(other_file) << "name: smoke\nbase: " << kSweeps << "smoke_base.yaml\n"
                            << "parameters:\n  - {path: controller.type, values: [spva, ppva]}\n"
                            << "  - {path: seed, values: [1, 2, 3, 4]}\n";
  const SweepSpec other = LoadSweep(other_file);
  ASSERT_NE(other.hash, s.hash);
  const std::string foreign = ErrorOf({one, two, WriteShard(other, 3, 3, "o")});
  EXPECT_NE(foreign.find("not of the same sweep"), std::string::npos) << foreign;
  EXPECT_NE(foreign.find("gather_o3of3"), std::string::npos) << foreign;

  // a shard whose row was edited by hand (ppva -> spva): refused naming the folder's
  // results.csv, its line and its case
  {
    std::string text = pneumarm::testing::ReadText(two / "results.csv");
    const std::size_t at = text.find("\n4,ppva,");
    ASSERT_NE(at, std::string::npos) << text;
    text.replace(at, 8, "\n4,spva,");
    std::ofstream(two / "results.csv", std::ios::trunc) << text;
    const std::string edited = ErrorOf({one, two, three});
    EXPECT_NE(edited.find((two / "results.csv").string() + ": line 3 (case 4): the row is not"),
              std::string::npos) << edited;
  }

  // a slice whose rows are not its cases
  WriteTable(two, MakeTable(s, Shard{2, 3}, Results({1, 4})));
  EXPECT_NE(ErrorOf({one, two, three}).find("exactly the cases"), std::string::npos);
}

// a job array's tasks that claimed cases: any split gathers into the unsharded table,
// as long as every case is in exactly one shard
TEST(Gather, ClaimedShardsHoldingEachCaseOnceMerge) {
  const SweepSpec s = LoadSweep(kSweeps + "smoke.yaml");
  int folders = 0;
  const auto claimed = [&](std::size_t k, const std::vector<std::size_t>& cases) {
    const std::filesystem::path dir =
        pneumarm::testing::FreshTempDir("gather_claimed" + std::to_string(++folders));
    ResultsTable t = MakeTable(s, Shard{k, 2}, Results(cases));
    t.claimed = true;
    WriteTable(dir, t);
    return dir;
  };
  const std::filesystem::path whole = pneumarm::testing::FreshTempDir("gather_claimed_whole");
  WriteTable(whole, MakeTable(s, Shard{}, Results(ShardCases(8, Shard{}))));
  const auto one = claimed(1, {0, 2, 3, 4, 6});
  const auto two = claimed(2, {1, 5, 7});
  EXPECT_TRUE(ReadTable(one).claimed);
  EXPECT_NE(pneumarm::testing::ReadText(one / "summary.json").find("\"cases\": \"claimed\""),
            std::string::npos);
  const std::filesystem::path merged = pneumarm::testing::FreshTempDir("gather_claimed_merged");
  WriteTable(merged, GatherShards({two, one}));
  EXPECT_EQ(pneumarm::testing::ReadText(merged / "results.csv"), pneumarm::testing::ReadText(whole / "results.csv"));
  EXPECT_EQ(pneumarm::testing::ReadText(merged / "summary.json"), pneumarm::testing::ReadText(whole / "summary.json"));
  // one task may have taken every case
  const auto none = claimed(2, {});
  const auto all = claimed(1, ShardCases(8, Shard{}));
  const auto lines = [](const ResultsTable& t) {
    std::vector<std::string> l;
    for (const ResultRow& row : t.rows) l.push_back(RowText(row));
    return l;
  };
  EXPECT_EQ(lines(GatherShards({all, none})), lines(ReadTable(whole)));

  const std::string twice = ErrorOf({one, claimed(2, {1, 4, 5, 7})});
  EXPECT_NE(twice.find("case 4 is in"), std::string::npos) << twice;
  const std::string lost = ErrorOf({one, claimed(2, {1, 7})});
  EXPECT_NE(lost.find("case 5 of 'smoke' is in none"), std::string::npos) << lost;
  const std::string mixed = ErrorOf({one, WriteShard(s, 2, 2, "c")});
  EXPECT_NE(mixed.find("is a slice"), std::string::npos) << mixed;
}

}  // namespace
}  // namespace pneumarm::sweep
