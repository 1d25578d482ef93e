#pragma once
// A sweep as a Slurm job array: DIR/sweep.sbatch runs shard K of N in array task K
// ($SLURM_ARRAY_TASK_ID, into DIR/shards/K), DIR/gather.sbatch gathers the N shards
// into DIR/result once every task succeeded (--dependency=afterok). Submission and
// waiting go through Slurm's own clients (sbatch --parsable, scontrol).

#include <cstddef>
#include <filesystem>
#include <string>

namespace pneumarm::sweep {

// what the scripts run
struct SlurmJob {
  std::filesystem::path program;     // the pneumarm executable (absolute)
  std::filesystem::path sweep_file;  // the sweep (absolute)
  std::filesystem::path dir;         // the job's folder (absolute)
  std::string name;                  // the sweep's name (job names)
  std::string hash;                  // the sweep's spec hash (comments)
  std::size_t array = 1;             // tasks, one shard each (>= 1)
  int jobs_per_task = 1;             // threads of a task, its --cpus-per-task
};

// DIR/shards/K, DIR/result: where the tasks and the gather job write
std::filesystem::path ShardDir(const std::filesystem::path& dir, std::size_t k);
std::filesystem::path ResultDir(const std::filesystem::path& dir);

// writes DIR/sweep.sbatch and DIR/gather.sbatch (DIR and DIR/logs created); throws
// OptionError (naming the SlurmJob field) for a path Slurm's #SBATCH lines cannot
// carry (blanks, quotes)
void WriteSlurmScripts(const SlurmJob& job);

// the job ids of a submission
struct SubmittedJobs {
  std::string array_job;
  std::string gather_job;
  std::filesystem::path dir;  // the job's folder ("" : not watched)
};

// submits DIR/sweep.sbatch, then DIR/gather.sbatch depending on it; throws InputError
// with sbatch's message when a submission is refused
SubmittedJobs SubmitSlurm(const std::filesystem::path& dir);

// polls scontrol every `poll_s` until the gather job completes; throws InputError when
// it fails, is cancelled, or can never run (a task failed), or after `deadline_s`.
// Between polls it watches DIR/result (every 50 ms, a stat): once the gather job has
// renamed a new result into place it polls at that rate until the job has ended, so the
// wait returns within about 50 ms of the job's end rather than half a poll later on
// average (a shared file system that shows the folder late leaves the poll)
void WaitForGather(const SubmittedJobs& jobs, double poll_s, double deadline_s);

}  // namespace pneumarm::sweep
