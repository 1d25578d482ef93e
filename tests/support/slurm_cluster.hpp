#pragma once
// A single-node Slurm cluster on this machine for the tests: munged with a generated
// key, slurmctld and slurmd (as root, in the foreground) with a generated slurm.conf
// in a temporary folder, on free local ports, with the CPUs nproc reports. Processes
// are tracked by linuxproc and tasks need no cgroups (proctrack/linuxproc, task/none),
// so it runs in a container. Start() says why when it cannot start; the destructor
// stops the daemons it started. Used by the Slurm test and the Slurm benchmark.

#include <netinet/in.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run_command.hpp"

namespace pneumarm::testing {

class SlurmCluster {
 public:
  SlurmCluster() = default;
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;
  ~SlurmCluster() { Stop(); }

  // starts the daemons and waits (generous deadline) for the node to be idle; returns
  // "" or why the cluster could not start (with the daemon's own message)
  std::string Start() {
    if (geteuid() != 0) return "slurmd and slurmctld run as root here; the tests are not root";
    for (const char* tool : {"munged", "slurmctld", "slurmd", "sbatch", "sinfo", "scontrol"}) {
      if (RunCommand(std::string("command -v ") + tool + " >/dev/null").exit_code != 0) {
        return std::string(tool) + " is not installed (scripts/setup installs slurm-wlm, munge)";
      }
    }
    std::string pattern = (std::filesystem::temp_directory_path() / "pneumarm-slurm-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) return "cannot create a temporary folder";
    dir_ = pattern;
    std::filesystem::create_directories(dir_ / "state");
    std::filesystem::create_directories(dir_ / "spool");
    WriteKey();
    const std::string socket = (dir_ / "munge.socket").string();
    Spawn({"munged", "-F", "-f", "--socket=" + socket, "--key-file=" + (dir_ / "munge.key").string(),
           "--log-file=" + (dir_ / "munged.log").string(),
           "--pid-file=" + (dir_ / "munged.pid").string(),
           "--seed-file=" + (dir_ / "munged.seed").string()},
          "munged");
    if (!WaitFor([&] { return std::filesystem::exists(socket); }, 30.0)) return Why("munged");
    WriteConfig(socket);
    setenv("SLURM_CONF", conf().c_str(), 1);
    Spawn({"slurmctld", "-D", "-f", conf().string()}, "slurmctld");
    Spawn({"slurmd", "-D", "-f", conf().string(), "-N", node_}, "slurmd");
    const bool idle = WaitFor(
        [&] {
          if (!Alive()) return true;
          const CommandResult r = RunCommand("sinfo -h -o %t 2>/dev/null");
          return r.exit_code == 0 && r.out.rfind("idle", 0) == 0;
        },
        120.0);
    if (!idle || !Alive()) return Why(dead_.empty() ? "slurmd" : dead_);
    return "";
  }

  // the cluster's slurm.conf (also in SLURM_CONF for the clients this process starts)
  std::filesystem::path conf() const { return dir_ / "slurm.conf"; }
  const std::filesystem::path& dir() const { return dir_; }

  void Stop() {
    // jobs still ending (a task that failed beside the one a wait reported) end first,
    // or their slurmstepd outlives slurmd (generous deadline)
    if (!pids_.empty() && Alive()) {
      WaitFor([] { return RunCommand("squeue -h 2>/dev/null").out.empty(); }, 30.0);
    }
    for (auto it = pids_.rbegin(); it != pids_.rend(); ++it) kill(it->first, SIGTERM);
    for (auto it = pids_.rbegin(); it != pids_.rend(); ++it) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
      while (waitpid(it->first, nullptr, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > deadline) {
          kill(it->first, SIGKILL);
          waitpid(it->first, nullptr, 0);
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    }
    pids_.clear();
    if (!dir_.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(dir_, ec);
    }
    unsetenv("SLURM_CONF");
  }

 private:
  static int FreePort() {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    close(fd);
    return ntohs(a.sin_port);
  }

  static std::string Read(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  void WriteKey() {
    std::ifstream random("/dev/urandom", std::ios::binary);
    std::string key(1024, '\0');
    random.read(key.data(), static_cast<std::streamsize>(key.size()));
    const std::filesystem::path file = dir_ / "munge.key";
    std::ofstream(file, std::ios::binary) << key;
    std::filesystem::permissions(file, std::filesystem::perms::owner_read);
  }

  void WriteConfig(const std::string& socket) {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    node_ = host;
    const std::string d = dir_.string();
    std::ofstream(dir_ / "plugstack.conf");
    std::ofstream c(conf());
    c << "ClusterName=pneumarmtest\n"
      << "SlurmctldHost=" << node_ << "(127.0.0.1)\n"
      << "SlurmctldPort=" << FreePort() << "\nSlurmdPort=" << FreePort() << "\n"
      << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << socket << "\n"
      << "SlurmUser=root\nSlurmdUser=root\n"
      << "StateSaveLocation=" << d << "/state\nSlurmdSpoolDir=" << d << "/spool\n"
      << "SlurmctldPidFile=" << d << "/slurmctld.pid\nSlurmdPidFile=" << d << "/slurmd.pid\n"
      << "SlurmctldLogFile=" << d << "/slurmctld.log\nSlurmdLogFile=" << d << "/slurmd.log\n"
      << "PlugStackConfig=" << d << "/plugstack.conf\n"
      << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
      << "SchedulerType=sched/backfill\nSelectType=select/cons_tres\n"
      // a job submitted is scheduled at the controller's next pass (its background
      // thread's, once a second) instead of up to 3 s after the previous pass (the
      // default batch_sched_delay, meant for high submission rates): the array's start
      // (bench/sweep_bench.cpp, BM_SlurmOverhead)
      << "SchedulerParameters=batch_sched_delay=0\n"
      << "SelectTypeParameters=CR_Core\nReturnToService=2\nMpiDefault=none\n"
      << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
      << "JobCompType=jobcomp/none\n"
      << "NodeName=" << node_ << " NodeAddr=127.0.0.1 CPUs=" << std::thread::hardware_concurrency()
      << " State=UNKNOWN\n"
      << "PartitionName=test Nodes=" << node_ << " Default=YES MaxTime=INFINITE State=UP\n";
  }

  void Spawn(const std::vector<std::string>& args, const std::string& name) {
    const std::string log = (dir_ / (name + ".out")).string();
    const pid_t pid = fork();
    if (pid == 0) {
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      std::vector<char*> argv;
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execvp(argv[0], argv.data());
      _exit(127);
    }
    pids_.emplace_back(pid, name);
  }

  // every daemon still running (the first that is not is remembered)
  bool Alive() {
    for (const auto& [pid, name] : pids_) {
      if (waitpid(pid, nullptr, WNOHANG) != 0) {
        dead_ = name;
        return false;
      }
    }
    return true;
  }

  template <typename F>
  static bool WaitFor(F ready, double deadline_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(deadline_s);
    while (!ready()) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return true;
  }

  // a daemon's own last words
  std::string Why(const std::string& name) {
    std::string text = Read(dir_ / (name + ".out")) + Read(dir_ / (name + ".log"));
    if (text.size() > 1500) text = text.substr(text.size() - 1500);
    return name + " did not come up: " + text;
  }

  std::filesystem::path dir_;
  std::string node_;
  std::vector<std::pair<pid_t, std::string>> pids_;
  std::string dead_;
};

}  // namespace pneumarm::testing
