// pneumarm compare on a small comparison (two laws on three sampled rigs of the smoke
// sweep's 3 s move): the local run, its two slices gathered and the Slurm job arrays on
// a single-node cluster on this machine give the same tables and statistics byte for
// byte, with the figures; bad input is exit code 2 with nothing written.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/files.hpp"
#include "../support/run_command.hpp"
#include "../support/slurm_cluster.hpp"

namespace pneumarm::cli {
namespace {

namespace fs = std::filesystem;

using pneumarm::testing::ReadText;
using pneumarm::testing::RunPneumarm;

// the comparison's files in a fresh folder: the rigs, 3 Latin-hypercube samples of the
// valve's dead zone and the noise seed on the smoke base; the laws ppva and cascade
fs::path SmallComparison(const std::string& name, const std::string& controllers =
                             "[{type: ppva}, {type: cascade, cascade: {coulomb_friction_n: 25}}]") {
  const fs::path dir = pneumarm::testing::FreshTempDir(name);
  std::ofstream(dir / "rigs.yaml")
      << "base: " << PNEUMARM_SOURCE_DIR << "/config/sweeps/smoke_base.yaml\n"
      << "design: latin_hypercube\ncases: 3\nseed: 5\nparameters:\n"
      << "  - {path: robot.pneumatics.valve.dead_zone_fraction, range: [0.04, 0.06]}\n"
      << "  - {path: seed, range: [1, 100], integer: true}\n";
  std::ofstream(dir / "small.yaml") << "rigs: rigs.yaml\ntrace_case: 1\ncontrollers: "
                                    << controllers << "\n";
  return dir / "small.yaml";
}

// the outputs that must agree between two runs of the same comparison
void ExpectSameOutputs(const fs::path& a, const fs::path& b) {
  for (const char* file :
       {"comparison.json", "distributions.csv", "pairwise.csv", "comparison.md",
        "runs/ppva/results.csv", "runs/ppva/summary.json", "runs/cascade/results.csv",
        "runs/cascade/summary.json", "sweeps/ppva.yaml", "sweeps/cascade.yaml"}) {
    EXPECT_EQ(ReadText(a / file), ReadText(b / file)) << file;
  }
  pneumarm::testing::ExpectPng(b / "box_tracking_max_mm.png", 8000);  // a sparse figure
  pneumarm::testing::ExpectPng(b / "box_chattering_v_per_s.png", 8000);
  pneumarm::testing::ExpectPng(b / "error_traces.png");
}

TEST(CompareCli, LocalShardedAndSlurmRunsAgree) {
  const fs::path file = SmallComparison("compare_cli_runs");
  const fs::path root = file.parent_path();
  const testing::CommandResult local =
      RunPneumarm("compare " + file.string() + " --jobs 2 --out " + (root / "local").string());
  ASSERT_EQ(local.exit_code, 0) << local.out;
  EXPECT_NE(local.out.find("2 controllers on 3 rigs"), std::string::npos) << local.out;
  const std::string json = ReadText(root / "local" / "comparison.json");
  EXPECT_NE(json.find("\"interval\": \"Wilson score, 95 %"), std::string::npos) << json;
  // both ordered pairs on every metric
  EXPECT_NE(ReadText(root / "local" / "pairwise.csv").find("tracking_max_mm,cascade,ppva,3,"),
            std::string::npos);
  pneumarm::testing::ExpectPng(root / "local" / "box_tracking_max_mm.png", 8000);

  for (const char* k : {"1", "2"}) {
    const testing::CommandResult shard =
        RunPneumarm("compare " + file.string() + " --jobs 1 --shard " + k + "/2 --out " +
                    (root / (std::string("shard") + k)).string());
    ASSERT_EQ(shard.exit_code, 0) << shard.out;
  }
  EXPECT_FALSE(fs::exists(root / "shard1" / "comparison.json"));  // a slice is no comparison
  const testing::CommandResult gathered =
      RunPneumarm("compare " + file.string() + " --shards " + (root / "shard1").string() + " " +
                  (root / "shard2").string() + " --out " + (root / "gathered").string());
  ASSERT_EQ(gathered.exit_code, 0) << gathered.out;
  ExpectSameOutputs(root / "local", root / "gathered");

  pneumarm::testing::SlurmCluster cluster;
  const std::string why = cluster.Start();
  if (!why.empty()) GTEST_SKIP() << "no single-node Slurm cluster here: " << why;
  const testing::CommandResult slurm =
      RunPneumarm("compare " + file.string() + " --slurm --array 2 --wait-timeout 240 --out " +
                  (root / "slurm").string());
  ASSERT_EQ(slurm.exit_code, 0) << slurm.out;
  EXPECT_NE(slurm.out.find("ppva: job array "), std::string::npos) << slurm.out;
  EXPECT_TRUE(fs::is_directory(root / "slurm" / "jobs" / "cascade" / "result"));
  ExpectSameOutputs(root / "local", root / "slurm");
}

TEST(CompareCli, BadInputIsExitCodeTwoWithNothingWritten) {
  const fs::path file = SmallComparison("compare_cli_bad", "[{type: ppva}, {type: ppva}]");
  const fs::path out = file.parent_path() / "out";
  for (const std::string& args :
       {"compare " + file.string() + " --out " + out.string(),
        "compare " + SmallComparison("compare_cli_ok").string() + " --shard 3/2 --out " +
            out.string(),
        "compare " + SmallComparison("compare_cli_ok2").string() + " --array 2 --out " +
            out.string()}) {
    const testing::CommandResult r = RunPneumarm(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

}  // namespace
}  // namespace pneumarm::cli
