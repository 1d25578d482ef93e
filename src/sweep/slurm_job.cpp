#include "pneumarm/sweep/slurm_job.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>
#include <vector>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::sweep {
namespace {

std::string ShellQuote(const std::string& text) {
  std::string q = "'";
  for (const char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct ToolResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// runs a Slurm client with `args` and collects what it printed
ToolResult RunTool(const std::vector<std::string>& args) {
  std::string command;
  for (const std::string& a : args) command += (command.empty() ? "" : " ") + ShellQuote(a);
  command += " 2>&1";
  ToolResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) throw InputError(args.front() + ": cannot be started");
  std::array<char, 4096> chunk{};
  for (std::size_t n; (n = std::fread(chunk.data(), 1, chunk.size(), pipe)) > 0;) {
    r.output.append(chunk.data(), n);
  }
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  while (!r.output.empty() && (r.output.back() == '\n' || r.output.back() == ' ')) {
    r.output.pop_back();
  }
  return r;
}

// a path fit for an #SBATCH line and the scripts' quoting
// (`option`: the SlurmJob field that holds it)
void CheckPath(const std::filesystem::path& p, const char* option) {
  if (p.string().find_first_of(" \t\n\"'\\%") != std::string::npos) {
    throw OptionError(
        "", option,
        "'" + p.string() + "': a Slurm job's paths may not hold blanks, quotes, backslashes or %");
  }
}

std::string Submit(const std::vector<std::string>& args) {
  const ToolResult r = RunTool(args);
  // --parsable prints "jobid" or "jobid;cluster"
  const std::string id = r.output.substr(0, r.output.find(';'));
  if (r.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw InputError("sbatch " + args.back() + " was refused: " + r.output);
  }
  return id;
}

// how often the wait looks for the gather job's result between polls
constexpr int kWatchMs = 50;

// DIR/result's last write time; none when DIR is "" or the folder is absent
std::optional<std::filesystem::file_time_type> ResultStamp(const std::filesystem::path& dir) {
  if (dir.empty()) return std::nullopt;
  std::error_code ec;
  const std::filesystem::file_time_type t = std::filesystem::last_write_time(ResultDir(dir), ec);
  if (ec) return std::nullopt;
  return t;
}

// JobState and Reason of a job from `scontrol show job -o`
std::string Field(const std::string& record, const std::string& key) {
  const std::size_t at = record.find(" " + key + "=");
  if (at == std::string::npos) return "";
  const std::size_t begin = at + key.size() + 2;
  return record.substr(begin, record.find(' ', begin) - begin);
}

}  // namespace

std::filesystem::path ShardDir(const std::filesystem::path& dir, std::size_t k) {
  return dir / "shards" / std::to_string(k);
}

std::filesystem::path ResultDir(const std::filesystem::path& dir) { return dir / "result"; }

void WriteSlurmScripts(const SlurmJob& job) {
  CheckPath(job.dir, "dir");
  CheckPath(job.sweep_file, "sweep_file");
  CheckPath(job.program, "program");
  std::error_code ec;
  std::filesystem::create_directories(job.dir / "logs", ec);
  if (ec) {
    throw OptionError("", "dir", "'" + job.dir.string() + "': cannot be created: " + ec.message());
  }
  const std::string n = std::to_string(job.array);
  const std::string cpus = std::to_string(job.jobs_per_task);
  const std::string head = "# the sweep '" + job.name + "' (spec hash " + job.hash + "), " +
                           "written by pneumarm sweep --slurm\n";
  std::string array = "#!/bin/sh\n" + head +
                      "# array task K runs shard K of " + n + " into shards/K\n"
                      "#SBATCH --job-name=pneumarm-" + job.name + "\n"
                      "#SBATCH --array=1-" + n + "\n"
                      "#SBATCH --ntasks=1\n"
                      "#SBATCH --cpus-per-task=" + cpus + "\n"
                      "#SBATCH --output=" + (job.dir / "logs" / "shard-%a.out").string() + "\n"
                      "exec " + ShellQuote(job.program.string()) + " sweep " +
                      ShellQuote(job.sweep_file.string()) + " --out " +
                      ShellQuote((job.dir / "shards").string() + "/") +
                      "\"$SLURM_ARRAY_TASK_ID\" --shard \"$SLURM_ARRAY_TASK_ID/" + n +
                      "\" --jobs " + cpus + "\n";
  std::string gather = "#!/bin/sh\n" + head +
                       "# gathers the " + n + " shards into result/ once every task succeeded\n"
                       "#SBATCH --job-name=pneumarm-" + job.name + "-gather\n"
                       "#SBATCH --ntasks=1\n"
                       "#SBATCH --cpus-per-task=1\n"
                       "#SBATCH --output=" + (job.dir / "logs" / "gather.out").string() + "\n"
                       "exec " + ShellQuote(job.program.string()) + " sweep gather";
  for (std::size_t k = 1; k <= job.array; ++k) {
    gather += " " + ShellQuote(ShardDir(job.dir, k).string());
  }
  gather += " --out " + ShellQuote(ResultDir(job.dir).string()) + "\n";
  config::WriteFileAtomically(job.dir / "sweep.sbatch", array);
  config::WriteFileAtomically(job.dir / "gather.sbatch", gather);
}

SubmittedJobs SubmitSlurm(const std::filesystem::path& dir) {
  SubmittedJobs jobs;
  jobs.array_job = Submit({"sbatch", "--parsable", (dir / "sweep.sbatch").string()});
  jobs.gather_job = Submit({"sbatch", "--parsable", "--dependency=afterok:" + jobs.array_job,
                            (dir / "gather.sbatch").string()});
  jobs.dir = dir;
  return jobs;
}

void WaitForGather(const SubmittedJobs& jobs, double poll_s, double deadline_s) {
  const auto start = std::chrono::steady_clock::now();
  const std::optional<std::filesystem::file_time_type> old_result = ResultStamp(jobs.dir);
  while (true) {
    const ToolResult r = RunTool({"scontrol", "show", "job", "-o", jobs.gather_job});
    if (r.exit_code != 0) {
      throw InputError("scontrol show job " + jobs.gather_job + ": " + r.output);
    }
    const std::string record = " " + r.output;
    const std::string state = Field(record, "JobState");
    const std::string reason = Field(record, "Reason");
    if (state == "COMPLETED") return;
    if (reason == "DependencyNeverSatisfied") {
      RunTool({"scancel", jobs.gather_job});
      throw InputError("a task of job array " + jobs.array_job +
                       " failed, so gather job " + jobs.gather_job +
                       " cannot run (cancelled); see the job folder's logs/");
    }
    if (state != "PENDING" && state != "RUNNING" && state != "CONFIGURING" &&
        state != "COMPLETING" && !state.empty()) {
      throw InputError("gather job " + jobs.gather_job + " ended " + state +
                       " (reason " + reason + "); see the job folder's logs/gather.out");
    }
    const double waited_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (waited_s > deadline_s) {
      throw InputError("gather job " + jobs.gather_job + " still " + state + " after " +
                       std::to_string(static_cast<int>(deadline_s)) + " s");
    }
    // until the next poll, unless the gather job's result appears (renamed into place
    // when complete, just before the job ends): then poll again at once
    const auto next = std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(poll_s));
    for (auto now = std::chrono::steady_clock::now(); now < next;
         now = std::chrono::steady_clock::now()) {
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
          next - now, std::chrono::milliseconds(kWatchMs)));
      if (ResultStamp(jobs.dir) != old_result) break;
    }
  }
}

}  // namespace pneumarm::sweep
