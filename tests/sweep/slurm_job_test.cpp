// Slurm job arrays: the script, the done marks by which the last task to finish
// gathers, the tasks' command outside Slurm, and a real single-node cluster on this
// machine that runs the smoke sweep as an array, whose gathered result must equal the
// local run byte for byte; a failed task leaves no result and the wait says so.

#include "pneumarm/sweep/slurm_job.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <future>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include "../support/run_command.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/sweep/results_table.hpp"
#include "pneumarm/sweep/sweep_spec.hpp"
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

TEST(SlurmScript, ArrayTasksRunTheirShardAsTasksOfTheJob) {
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("slurm_scripts");
  // an earlier submission's folder (pneumarm's: it holds the marker): its marks go,
  // anything else in done/ stays
  config::MakeOutputFolderInPlace(dir, "dir", "sweep --slurm", {});
  std::filesystem::create_directories(DoneDir(dir) / "12.gather");
  std::ofstream(DoneDir(dir) / "12.3").close();
  std::ofstream(DoneDir(dir) / "notes.txt") << "mine\n";
  WriteSlurmScript(Job(dir));
  const std::string array = pneumarm::testing::ReadText(dir / "sweep.sbatch");
  EXPECT_NE(array.find("#SBATCH --array=1-3\n"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --cpus-per-task=2\n"), std::string::npos) << array;
  EXPECT_NE(array.find("--shard \"$SLURM_ARRAY_TASK_ID/3\" --jobs 2 --spec-hash 0123456789abcdef "
                       "--job-dir '" + dir.string() + "' --job-id \"$SLURM_ARRAY_JOB_ID\"\n"),
            std::string::npos)
      << array;
  EXPECT_NE(array.find("spec hash 0123456789abcdef"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "gather.sbatch"));
  EXPECT_TRUE(std::filesystem::is_directory(dir / "logs"));
  EXPECT_FALSE(std::filesystem::exists(DoneDir(dir) / "12.gather"));
  EXPECT_FALSE(std::filesystem::exists(DoneDir(dir) / "12.3"));
  EXPECT_EQ(pneumarm::testing::ReadText(DoneDir(dir) / "notes.txt"), "mine\n");

  SlurmJob blank = Job(pneumarm::testing::FreshTempDir("slurm scripts"));
  try {
    WriteSlurmScript(blank);
    ADD_FAILURE() << "a folder with a blank was accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.option(), "dir") << e.what();  // the field, for a front end to name its flag
    EXPECT_NE(std::string(e.what()).find("slurm scripts"), std::string::npos) << e.what();
  }

  // a folder pneumarm did not write is not a job's folder: refused, untouched
  const std::filesystem::path mine = pneumarm::testing::FreshTempDir("slurm_users_folder");
  std::ofstream(mine / "notes.txt") << "mine\n";
  EXPECT_THROW(WriteSlurmScript(Job(mine)), OptionError);
  EXPECT_FALSE(std::filesystem::exists(mine / "sweep.sbatch"));
  EXPECT_FALSE(std::filesystem::exists(mine / "logs"));
}

// the last shard to be marked done gathers, whatever the order; another job's marks
// in the same folder do not count, and a task run again does not gather again
TEST(SlurmScript, TheLastTaskToFinishGathersOnce) {
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("slurm_done_marks");
  EXPECT_FALSE(MarkShardDone(dir, "40", 2, 3));
  EXPECT_FALSE(MarkShardDone(dir, "41", 1, 3));  // another job
  EXPECT_FALSE(MarkShardDone(dir, "41", 3, 3));
  EXPECT_FALSE(MarkShardDone(dir, "40", 3, 3));
  EXPECT_TRUE(MarkShardDone(dir, "40", 1, 3));
  EXPECT_FALSE(MarkShardDone(dir, "40", 1, 3));  // requeued after the gather
  EXPECT_FALSE(MarkShardDone(dir, "40", 2, 3));
  EXPECT_TRUE(MarkShardDone(dir, "41", 2, 3));
  EXPECT_TRUE(MarkShardDone(dir, "7", 1, 1));  // one task: it gathers
}

// a case goes to the first task that claims it; the same task run again keeps it
TEST(SlurmScript, ACaseIsClaimedByOneTaskAndKeptOnItsRerun) {
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("slurm_claims");
  config::MakeOutputFolderInPlace(dir, "dir", "sweep --slurm", {});  // a job's folder
  EXPECT_TRUE(ClaimCase(dir, "40", 5, 2));
  EXPECT_FALSE(ClaimCase(dir, "40", 5, 1));
  EXPECT_TRUE(ClaimCase(dir, "40", 5, 2));  // task 2 run again by Slurm
  EXPECT_TRUE(ClaimCase(dir, "41", 5, 1));  // another job
  // a new submission's script clears the earlier claims
  SlurmJob job = Job(dir);
  WriteSlurmScript(job);
  EXPECT_TRUE(ClaimCase(dir, "40", 5, 1));
}

// tasks ending together: exactly one gathers, in every round
TEST(SlurmScript, OfTasksEndingTogetherExactlyOneGathers) {
  const std::filesystem::path dir = pneumarm::testing::FreshTempDir("slurm_done_race");
  constexpr std::size_t kTasks = 4;
  for (int round = 0; round < 50; ++round) {
    const std::string id = std::to_string(1000 + round);
    std::atomic<int> ready{0}, gathering{0};
    std::vector<std::thread> tasks;
    for (std::size_t k = 1; k <= kTasks; ++k) {
      tasks.emplace_back([&, k] {
        ++ready;
        while (ready < static_cast<int>(kTasks)) std::this_thread::yield();
        if (MarkShardDone(dir, id, k, kTasks)) ++gathering;
      });
    }
    for (std::thread& t : tasks) t.join();
    EXPECT_EQ(gathering, 1) << "round " << round;
  }
}

// the tasks' command without Slurm, one after the other: the first claims every case
// (its own slice, then the other's), the second finds none left and gathers DIR/result,
// equal to the unsharded run; bad combinations are refused
TEST(SlurmScript, TheTasksCommandGathersAfterTheLastShard) {
  const std::filesystem::path root = pneumarm::testing::FreshTempDir("slurm_task_command");
  const testing::CommandResult local =
      testing::RunPneumarm("sweep " + kSmoke + " --out " + (root / "local").string() + " --jobs 2");
  ASSERT_EQ(local.exit_code, 0) << local.out;
  const std::string hash = LoadSweep(kSmoke).hash;
  const std::filesystem::path dir = root / "job";
  const auto task = [&](const std::string& shard) {
    return testing::RunPneumarm("sweep " + kSmoke + " --shard " + shard + " --jobs 1 --spec-hash " +
                                hash + " --job-dir " + dir.string() + " --job-id 77");
  };
  const testing::CommandResult second = task("2/2");
  ASSERT_EQ(second.exit_code, 0) << second.out;
  EXPECT_NE(second.out.find("8 of 8 cases (shard 2/2, claimed)"), std::string::npos) << second.out;
  EXPECT_FALSE(std::filesystem::exists(ResultDir(dir)));
  const testing::CommandResult first = task("1/2");
  ASSERT_EQ(first.exit_code, 0) << first.out;
  EXPECT_NE(first.out.find("0 of 8 cases (shard 1/2, claimed)"), std::string::npos) << first.out;
  EXPECT_NE(first.out.find("8 cases gathered from 2 shards"), std::string::npos) << first.out;
  EXPECT_EQ(pneumarm::testing::ReadText(ResultDir(dir) / "results.csv"),
            pneumarm::testing::ReadText(root / "local" / "results.csv"));
  EXPECT_EQ(pneumarm::testing::ReadText(ResultDir(dir) / "summary.json"),
            pneumarm::testing::ReadText(root / "local" / "summary.json"));

  const std::string base = "sweep " + kSmoke + " --shard 1/2 ";
  for (const std::string& args :
       {base + "--job-dir " + dir.string(), base + "--job-id 77",
        base + "--job-dir " + dir.string() + " --job-id 7x",
        base + "--job-dir " + dir.string() + " --job-id 77 --out " + (root / "other").string(),
        "sweep " + kSmoke + " --job-dir " + dir.string() + " --job-id 77"}) {
    const testing::CommandResult r = testing::RunPneumarm(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(root / "other"));
}

TEST(SlurmCluster, GatheredArrayEqualsTheLocalRunAndAFailedTaskLeavesNoResult) {
  testing::SlurmCluster cluster;
  const std::string why = cluster.Start();
  if (!why.empty()) GTEST_SKIP() << "no single-node Slurm cluster here: " << why;

  const std::filesystem::path root = pneumarm::testing::FreshTempDir("slurm_cluster_sweep");
  // both with a --set that leaves the cases as they are (the smoke sweep is a grid), so
  // that the gathered folder must carry the set.yaml every shard folder has
  const std::string set = " --set design=grid";
  const testing::CommandResult local = testing::RunPneumarm(
      "sweep " + kSmoke + " --out " + (root / "local").string() + " --jobs 2" + set);
  ASSERT_EQ(local.exit_code, 0) << local.out;
  const testing::CommandResult slurm = testing::RunPneumarm(
      "sweep " + kSmoke + " --slurm --array 3 --submit --wait --wait-timeout 240 --out " +
      (root / "slurm").string() + set);
  std::string logs;
  for (const char* log : {"shard-1.out", "shard-2.out", "shard-3.out"}) {
    logs += pneumarm::testing::ReadText(root / "slurm" / "logs" / log);
  }
  ASSERT_EQ(slurm.exit_code, 0) << slurm.out << logs;
  EXPECT_NE(slurm.out.find("submitted: job array "), std::string::npos) << slurm.out;
  // one of the three tasks gathered
  EXPECT_NE(logs.find("8 cases gathered from 3 shards"), std::string::npos) << logs;
  const std::filesystem::path result = ResultDir(root / "slurm");
  EXPECT_EQ(pneumarm::testing::ReadText(result / "results.csv"), pneumarm::testing::ReadText(root / "local" / "results.csv"));
  EXPECT_EQ(pneumarm::testing::ReadText(result / "summary.json"), pneumarm::testing::ReadText(root / "local" / "summary.json"));
  EXPECT_TRUE(ReadTable(root / "slurm" / "shards" / "2").claimed);
  // the --set record: in the gathered folder as in each shard's and the local run's
  const std::string record = pneumarm::testing::ReadText(root / "local" / "set.yaml");
  EXPECT_NE(record.find("design: grid"), std::string::npos) << record;
  EXPECT_EQ(pneumarm::testing::ReadText(result / "set.yaml"), record);
  for (const char* shard : {"1", "2", "3"}) {
    EXPECT_EQ(pneumarm::testing::ReadText(root / "slurm" / "shards" / shard / "set.yaml"), record)
        << shard;
  }

  // the wait returns when the result appears, not at its next poll of scontrol (here
  // never: the poll interval is a day)
  {
    SlurmJob job = Job(root / "woken");
    job.array = 2;
    job.jobs_per_task = 1;
    job.hash = LoadSweep(kSmoke).hash;
    WriteSlurmScript(job);
    const SubmittedJob submitted = SubmitSlurm(job.dir);
    auto done = std::make_shared<std::promise<std::string>>();
    std::future<std::string> waited = done->get_future();
    std::thread([submitted, done] {
      try {
        WaitForResult(submitted, 86400.0, 86400.0);
        done->set_value("");
      } catch (const std::exception& e) {
        done->set_value(e.what());
      }
    }).detach();
    // generous: the smoke sweep's two tasks take seconds
    ASSERT_EQ(waited.wait_for(std::chrono::seconds(240)), std::future_status::ready)
        << "the wait slept through the result's arrival";
    EXPECT_EQ(waited.get(), "");
    EXPECT_EQ(pneumarm::testing::ReadText(ResultDir(job.dir) / "results.csv"),
              pneumarm::testing::ReadText(root / "local" / "results.csv"));
    // and not before every task has ended (the gathering one exits after the result)
    const testing::CommandResult state =
        testing::RunCommand("scontrol show job -o " + submitted.array_job + " 2>&1");
    EXPECT_EQ(state.exit_code, 0) << state.out;
    EXPECT_NE(state.out.find("JobState=COMPLETED"), std::string::npos) << state.out;
    for (const char* running : {"PENDING", "RUNNING", "COMPLETING"}) {
      EXPECT_EQ(state.out.find(std::string("JobState=") + running), std::string::npos) << state.out;
    }
  }

  // tasks that fail (their sweep file gone) leave no result, and the wait says which
  const std::filesystem::path gone = root / "gone.yaml";
  SlurmJob job = Job(root / "failing");
  job.sweep_file = gone;
  job.array = 2;
  job.jobs_per_task = 1;
  // the smoke base is found next to the original
  std::ofstream(gone) << "base: " << PNEUMARM_SOURCE_DIR << "/config/sweeps/smoke_base.yaml\n"
                      << "parameters:\n  - {path: seed, values: [1, 2]}\n";
  WriteSlurmScript(job);
  std::filesystem::remove(gone);
  const SubmittedJob submitted = SubmitSlurm(job.dir);
  EXPECT_FALSE(submitted.array_job.empty());
  try {
    WaitForResult(submitted, 0.5, 240.0);
    ADD_FAILURE() << "the wait returned after the tasks failed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ended FAILED"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("logs/shard-"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(ResultDir(job.dir)));
}

}  // namespace
}  // namespace pneumarm::sweep
