// Slurm job arrays: the scripts, and a real single-node cluster on this machine that
// runs the smoke sweep as an array plus its gather job, which must equal the local run
// byte for byte; a failed task leaves the gather job unrunnable and the wait says so.

#include "pneumarm/sweep/slurm_job.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <future>
#include <memory>
#include <sstream>
#include <thread>

#include "../support/run_command.hpp"
#include "pneumarm/input_error.hpp"
#include "../support/slurm_cluster.hpp"
#include "../support/files.hpp"

namespace pneumarm::sweep {
namespace {

const std::string kSmoke = std::string(PNEUMARM_SOURCE_DIR) + "/config/sweeps/smoke.yaml";

SlurmJob Job(const std::filesystem::path& dir) {
  SlurmJob job;
  job.program = PNEUMARM_BINARY_DIR "/bin/pneumarm";
  job.sweep_file = kSmoke;
  job.dir = dir;
  job.name = "smoke";
  job.hash = "0123456789abcdef";
  job.array = 3;
  job.jobs_per_task = 2;
  return job;
}

TEST(SlurmScripts, ArrayTasksRunTheirShardAndTheGatherJobAllShards) {
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("slurm_scripts");
  WriteSlurmScripts(Job(dir));
  const std::string array = pneumarm::testing::ReadText(dir / "sweep.sbatch");
  EXPECT_NE(array.find("#SBATCH --array=1-3\n"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --cpus-per-task=2\n"), std::string::npos) << array;
  EXPECT_NE(array.find("--shard \"$SLURM_ARRAY_TASK_ID/3\" --jobs 2"), std::string::npos) << array;
  EXPECT_NE(array.find("spec hash 0123456789abcdef"), std::string::npos);
  const std::string gather = pneumarm::testing::ReadText(dir / "gather.sbatch");
  for (const char* shard : {"/shards/1'", "/shards/2'", "/shards/3'"}) {
    EXPECT_NE(gather.find(shard), std::string::npos) << gather;
  }
  EXPECT_EQ(gather.find("/shards/4'"), std::string::npos);
  EXPECT_NE(gather.find("--out '" + (dir / "result").string() + "'"), std::string::npos);
  EXPECT_TRUE(std::filesystem::is_directory(dir / "logs"));

  SlurmJob blank = Job(pneumarm::testing::FreshTempDir("slurm scripts"));
  try {
    WriteSlurmScripts(blank);
    ADD_FAILURE() << "a folder with a blank was accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.option(), "dir") << e.what();  // the field, for a front end to name its flag
    EXPECT_NE(std::string(e.what()).find("slurm scripts"), std::string::npos) << e.what();
  }
}

TEST(SlurmCluster, GatheredArrayEqualsTheLocalRunAndAFailedTaskStopsTheGather) {
  testing::SlurmCluster cluster;
  const std::string why = cluster.Start();
  if (!why.empty()) GTEST_SKIP() << "no single-node Slurm cluster here: " << why;

  const std::filesystem::path root = pneumarm::testing::FreshTempDir("slurm_cluster_sweep");
  const testing::CommandResult local =
      testing::RunPneumarm("sweep " + kSmoke + " --out " + (root / "local").string() + " --jobs 2");
  ASSERT_EQ(local.exit_code, 0) << local.out;
  const testing::CommandResult slurm = testing::RunPneumarm(
      "sweep " + kSmoke + " --slurm --array 3 --submit --wait --wait-timeout 240 --out " +
      (root / "slurm").string());
  ASSERT_EQ(slurm.exit_code, 0) << slurm.out << pneumarm::testing::ReadText(root / "slurm" / "logs" / "gather.out");
  EXPECT_NE(slurm.out.find("submitted: array job "), std::string::npos) << slurm.out;
  const std::filesystem::path result = ResultDir(root / "slurm");
  EXPECT_EQ(pneumarm::testing::ReadText(result / "results.csv"), pneumarm::testing::ReadText(root / "local" / "results.csv"));
  EXPECT_EQ(pneumarm::testing::ReadText(result / "summary.json"), pneumarm::testing::ReadText(root / "local" / "summary.json"));
  EXPECT_EQ(pneumarm::testing::ReadText(root / "slurm" / "shards" / "2" / "results.csv").find("\n0,"), std::string::npos);

  // the wait returns when the gather job's result appears and the job has ended, not
  // at its next poll of scontrol (here never: the poll interval is a day)
  {
    SlurmJob job = Job(root / "woken");
    job.array = 2;
    job.jobs_per_task = 1;
    WriteSlurmScripts(job);
    const SubmittedJobs ids = SubmitSlurm(job.dir);
    auto done = std::make_shared<std::promise<std::string>>();
    std::future<std::string> waited = done->get_future();
    std::thread([ids, done] {
      try {
        WaitForGather(ids, 86400.0, 86400.0);
        done->set_value("");
      } catch (const std::exception& e) {
        done->set_value(e.what());
      }
    }).detach();
    // generous: the smoke sweep's array and gather take seconds
    ASSERT_EQ(waited.wait_for(std::chrono::seconds(240)), std::future_status::ready)
        << "the wait slept through the gather job's end";
    EXPECT_EQ(waited.get(), "");
    EXPECT_EQ(pneumarm::testing::ReadText(ResultDir(job.dir) / "results.csv"),
              pneumarm::testing::ReadText(root / "local" / "results.csv"));
  }

  // a task that fails (its sweep file gone) never lets the gather job run
  const std::filesystem::path gone = root / "gone.yaml";
  std::filesystem::copy_file(kSmoke, gone);
  SlurmJob job = Job(root / "failing");
  job.sweep_file = gone;
  job.array = 2;
  job.jobs_per_task = 1;
  // the smoke base is found next to the original
  std::ofstream(gone) << "base: " << PNEUMARM_SOURCE_DIR << "/config/sweeps/smoke_base.yaml\n"
                      << "parameters:\n  - {path: seed, values: [1, 2]}\n";
  WriteSlurmScripts(job);
  std::filesystem::remove(gone);
  const SubmittedJobs ids = SubmitSlurm(job.dir);
  EXPECT_NE(ids.array_job, ids.gather_job);
  try {
    WaitForGather(ids, 0.5, 240.0);
    ADD_FAILURE() << "the gather job ran after its tasks failed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("failed"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(ResultDir(job.dir)));
}

}  // namespace
}  // namespace pneumarm::sweep
