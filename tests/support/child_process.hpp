#pragma once
// The built pneumarm program as a child process the test can signal: started with
// SIGINT and SIGTERM at their defaults, its output to a file, waited for with a
// deadline; the conditions the signal tests wait on (a path appearing, no process
// left that the command started); and the signal test itself.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace pneumarm::testing {

// waits until `condition` holds or `deadline_s` passes; whether it held. Polls every
// 2 ms: the deadline is generous, the result does not depend on the machine's speed.
inline bool WaitUntil(const std::function<bool()>& condition, double deadline_s) {
  const auto until =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(deadline_s);
  while (!condition()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

// the entries of `dir` whose names contain `part`
inline std::vector<std::filesystem::path> EntriesContaining(const std::filesystem::path& dir,
                                                            const std::string& part) {
  std::vector<std::filesystem::path> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().filename().string().find(part) != std::string::npos) found.push_back(e.path());
  }
  return found;
}

// the processes whose parent is `parent` (from /proc), by id
inline std::vector<pid_t> ChildrenOf(pid_t parent) {
  std::vector<pid_t> children;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string stat;
    std::getline(in, stat);
    // pid (comm) state ppid ...: comm may hold spaces, so read after its last ')'
    const std::size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 1));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) children.push_back(std::stoi(name));
  }
  return children;
}

// `pneumarm args...` as a child of this process. The test process becomes a child
// subreaper, so that anything the command starts and leaves behind becomes this
// process's child once the command has ended (ChildrenOf(getpid()) then finds it).
class PneumarmProcess {
 public:
  PneumarmProcess(const std::vector<std::string>& args, const std::filesystem::path& log)
      : log_(log) {
    ::prctl(PR_SET_CHILD_SUBREAPER, 1);
    const std::string binary = PNEUMARM_BINARY_DIR "/bin/pneumarm";
    pid_ = ::fork();
    if (pid_ == 0) {
      ::signal(SIGINT, SIG_DFL);
      ::signal(SIGTERM, SIG_DFL);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      std::vector<char*> argv{const_cast<char*>(binary.c_str())};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(binary.c_str(), argv.data());
      ::_exit(127);
    }
  }
  ~PneumarmProcess() {
    if (code_ == kRunning && pid_ > 0) {
      ::kill(pid_, SIGKILL);
      Wait(30.0);
    }
  }
  PneumarmProcess(const PneumarmProcess&) = delete;
  PneumarmProcess& operator=(const PneumarmProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running() {
    Poll();
    return code_ == kRunning;
  }
  void Signal(int signal_number) const { ::kill(pid_, signal_number); }
  // its exit code if it exited, -100 - the signal's number if a signal killed it (so
  // that exit(143) and death by SIGTERM differ), -1 if still running after `deadline_s`
  int Wait(double deadline_s) {
    WaitUntil([this] { return !running(); }, deadline_s);
    return code_ == kRunning ? -1 : code_;
  }
  // what it printed (stdout and stderr)
  std::string output() const {
    std::ifstream in(log_);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

 private:
  static constexpr int kRunning = -1000;
  void Poll() {
    if (code_ != kRunning) return;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -100 - WTERMSIG(status);
    }
  }
  std::filesystem::path log_;
  pid_t pid_ = -1;
  int code_ = kRunning;
};

// sends `signal_number` to `pneumarm args` once `staged` exists, then checks the exit
// code 128 + signal, that no temporary output is left in `dir` and no process it
// started remains
inline void ExpectASignalLeavesNothing(const std::vector<std::string>& args,
                                const std::filesystem::path& dir,
                                const std::function<bool()>& staged, int signal_number) {
  PneumarmProcess p(args, dir.parent_path() / (dir.filename().string() + ".log"));
  ASSERT_TRUE(WaitUntil([&] { return staged() || !p.running(); }, 120.0));
  ASSERT_TRUE(p.running()) << "ended before its temporary output appeared: " << p.output();
  p.Signal(signal_number);
  EXPECT_EQ(p.Wait(120.0), 128 + signal_number) << p.output();
  EXPECT_NE(p.output().find(signal_number == SIGINT ? "stopped by SIGINT" : "stopped by SIGTERM"),
            std::string::npos)
      << p.output();
  EXPECT_TRUE(EntriesContaining(dir, ".tmp-").empty());
  const std::vector<pid_t> left = ChildrenOf(::getpid());
  EXPECT_TRUE(left.empty()) << left.size() << " processes left, the first " << left.front();
  for (pid_t pid : left) ::kill(pid, SIGKILL);
}

}  // namespace pneumarm::testing
