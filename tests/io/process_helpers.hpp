#pragma once
// Test helpers: the pneumarm binary run as separate processes (emulator and deploy on
// loopback), their output captured, their exit codes collected with a time limit.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace pneumarm::io::proc {

inline const std::string kBinary = PNEUMARM_BINARY_DIR "/bin/pneumarm";
inline const std::string kVariablePpva =
    PNEUMARM_SOURCE_DIR "/config/experiments/variable_ppva.yaml";

// a fresh temporary folder
inline std::filesystem::path TempDir(const std::string& stem) {
  std::string pattern = (std::filesystem::temp_directory_path() / (stem + "-XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

inline std::string ReadFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// a child process running `pneumarm args...`, stdout and stderr to files in `dir`
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::filesystem::path& dir,
        const std::string& name)
      : out_(dir / (name + ".out")), err_(dir / (name + ".err")) {
    pid_ = fork();
    if (pid_ == 0) {
      const int out = open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(out, STDOUT_FILENO);
      dup2(err, STDERR_FILENO);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(kBinary.c_str()));
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(kBinary.c_str(), argv.data());
      _exit(127);
    }
  }
  ~Child() {
    if (running()) {
      kill(pid_, SIGKILL);
      Wait(5.0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool running() const { return pid_ > 0 && code_ == kRunning; }
  void Signal(int signal_number) const {
    if (running()) kill(pid_, signal_number);
  }
  // the exit code (128 + signal if killed), or -1 if still running after timeout_s
  int Wait(double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (running()) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      if (std::chrono::steady_clock::now() > until) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return code_;
  }
  // waits until stdout holds `marker`; returns the text after it up to the line end
  std::string WaitForOutput(const std::string& marker, double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < until) {
      const std::string text = ReadFile(out_);
      const auto at = text.find(marker);
      if (at != std::string::npos) {
        const auto end = text.find('\n', at);
        if (end != std::string::npos)
          return text.substr(at + marker.size(), end - at - marker.size());
      }
      if (!running() || Wait(0.0) != -1) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    throw std::runtime_error("no \"" + marker + "\" from the child; stderr: " + ReadFile(err_));
  }
  std::string out() const { return ReadFile(out_); }
  std::string err() const { return ReadFile(err_); }
  // how often its main thread has gone to sleep by itself (voluntary context switches,
  // /proc/PID/status; 0 once it has ended): a paced loop sleeps once per period, so
  // this counts its periods from below
  long Sleeps() const {
    std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
    std::string key;
    while (status >> key) {
      if (key == "voluntary_ctxt_switches:") {
        long n = 0;
        status >> n;
        return n;
      }
    }
    return 0;
  }
  // waits until the child has slept at least `n` times (deadline: 60 s, or its end)
  bool WaitForSleeps(long n) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (running() && Wait(0.0) == -1 && std::chrono::steady_clock::now() < until) {
      if (Sleeps() >= n) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

 private:
  static constexpr int kRunning = -1000;
  pid_t pid_ = -1;
  int code_ = kRunning;
  std::filesystem::path out_;
  std::filesystem::path err_;
};

// `pneumarm emulate` on a free loopback port; the port from its first line
class Emulator {
 public:
  Emulator(const std::filesystem::path& dir, std::vector<std::string> flags,
           const std::string& experiment = kVariablePpva)
      : report_(dir / "report.json") {
    std::vector<std::string> args = {"emulate",  experiment,       "--listen",     "127.0.0.1:0",
                                     "--report", report_.string(), "--exit-after", "120"};
    args.insert(args.end(), flags.begin(), flags.end());
    child_ = std::make_unique<Child>(args, dir, "emulate");
    const std::string where = child_->WaitForOutput("listening on 127.0.0.1:", 30.0);
    port_ = std::stoi(where);
  }
  int port() const { return port_; }
  std::string url() const { return "modbus-tcp://127.0.0.1:" + std::to_string(port_); }
  Child& child() { return *child_; }
  // stops it with SIGTERM; the exit code
  int Stop() {
    child_->Signal(SIGTERM);
    return child_->Wait(10.0);
  }
  const std::filesystem::path& report() const { return report_; }

 private:
  std::filesystem::path report_;
  std::unique_ptr<Child> child_;
  int port_ = 0;
};

}  // namespace pneumarm::io::proc
