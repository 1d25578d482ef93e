// pneumarm sweep: the smoke sweep byte-identical when repeated and on any number of
// threads, shards gathered into the unsharded output, bad input exit code 2 with
// nothing written, no progress bar when stderr is not a terminal.

#include <gtest/gtest.h>

#include <algorithm>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/files.hpp"
#include "../support/run_command.hpp"

namespace pneumarm::sweep {
namespace {

const std::string kSmoke = std::string(PNEUMARM_SOURCE_DIR) + "/config/sweeps/smoke.yaml";

using pneumarm::testing::RunPneumarm;

std::filesystem::path Fresh(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(SweepCli, RepeatedShardedAndGatheredRunsAreByteIdentical) {
  const std::filesystem::path one = Fresh("sweep_cli_one");
  const std::filesystem::path two = Fresh("sweep_cli_two");
  const auto a = RunPneumarm("sweep " + kSmoke + " --out " + one.string() + " --jobs 1");
  ASSERT_EQ(a.exit_code, 0) << a.out;
  EXPECT_EQ(a.out.find("[#"), std::string::npos) << "a progress bar on a pipe: " << a.out;
  EXPECT_NE(a.out.find("8 of 8 cases (shard 1/1), 0 failed"), std::string::npos) << a.out;
  const auto b = RunPneumarm("sweep " + kSmoke + " --out " + two.string() + " --jobs 2");
  ASSERT_EQ(b.exit_code, 0) << b.out;
  const std::string csv = pneumarm::testing::ReadText(one / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
  EXPECT_EQ(pneumarm::testing::ReadText(two / "results.csv"), csv);
  EXPECT_EQ(pneumarm::testing::ReadText(two / "summary.json"), pneumarm::testing::ReadText(one / "summary.json"));

  const std::filesystem::path s1 = Fresh("sweep_cli_s1"), s2 = Fresh("sweep_cli_s2");
  ASSERT_EQ(RunPneumarm("sweep " + kSmoke + " --out " + s1.string() + " --shard 1/2").exit_code, 0);
  ASSERT_EQ(RunPneumarm("sweep " + kSmoke + " --out " + s2.string() + " --shard 2/2").exit_code, 0);
  const std::filesystem::path merged = Fresh("sweep_cli_merged");
  const auto g = RunPneumarm("sweep gather " + s2.string() + " " + s1.string() + " --out " +
                             merged.string());
  ASSERT_EQ(g.exit_code, 0) << g.out;
  EXPECT_EQ(pneumarm::testing::ReadText(merged / "results.csv"), csv);
  EXPECT_EQ(pneumarm::testing::ReadText(merged / "summary.json"), pneumarm::testing::ReadText(one / "summary.json"));
  // one slice alone is refused, naming the missing one
  const auto missing = RunPneumarm("sweep gather " + s1.string() + " --out " + merged.string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.out.find("shards 2 of 2"), std::string::npos) << missing.out;
  EXPECT_EQ(pneumarm::testing::ReadText(merged / "results.csv"), csv);  // the earlier output is left alone
}

TEST(SweepCli, BadInputIsExitCode2AndWritesNothing) {
  const std::filesystem::path out = Fresh("sweep_cli_bad");
  const std::string unknown = ::testing::TempDir() + "/sweep_cli_unknown.yaml";
  std::ofstream(unknown) << "base: " << PNEUMARM_SOURCE_DIR << "/config/sweeps/smoke_base.yaml\n"
                         << "parameters:\n  - {path: robot.pneumatics.valve.gain, values: [1]}\n";
  const auto u = RunPneumarm("sweep " + unknown + " --out " + out.string());
  EXPECT_EQ(u.exit_code, 2);
  EXPECT_NE(u.out.find("'robot.pneumatics.valve.gain'"), std::string::npos) << u.out;
  for (const std::string& args :
       {std::string("sweep ") + kSmoke + " --out " + out.string() + " --shard 3/2",
        std::string("sweep ") + kSmoke + " --out " + out.string() + " --array 2",
        std::string("sweep ") + kSmoke + " --out " + out.string() + " --slurm --shard 1/2",
        std::string("sweep ") + kSmoke + " --out " + out.string() + " --slurm --array 9",
        std::string("sweep ") + kSmoke,
        std::string("sweep /nonexistent.yaml --out ") + out.string()}) {
    const auto r = RunPneumarm(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace pneumarm::sweep
