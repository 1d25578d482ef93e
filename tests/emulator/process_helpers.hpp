#pragma once
// Test helpers of the I/O tests: the experiment they run, and `pneumarm emulate` as a
// separate process on a free loopback port (deploy and mbpoll reach it there).

#include <signal.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "../support/child_process.hpp"
#include "../support/files.hpp"

namespace pneumarm::emulator::proc {

inline const std::string kVariablePpva =
    PNEUMARM_SOURCE_DIR "/config/experiments/variable_ppva.yaml";

// `pneumarm emulate` on a free loopback port; the port from its first line
class Emulator {
 public:
  Emulator(const std::filesystem::path& dir, std::vector<std::string> flags,
           const std::string& experiment = kVariablePpva)
      : report_(dir / "report.json") {
    std::vector<std::string> args = {"emulate",  experiment,       "--listen",     "127.0.0.1:0",
                                     "--report", report_.string(), "--exit-after", "120"};
    args.insert(args.end(), flags.begin(), flags.end());
    child_ = std::make_unique<testing::PneumarmProcess>(args, dir, "emulate");
    const std::string where = child_->WaitForOutput("listening on 127.0.0.1:", 30.0);
    port_ = std::stoi(where);
  }
  int port() const { return port_; }
  std::string url() const { return "modbus-tcp://127.0.0.1:" + std::to_string(port_); }
  testing::PneumarmProcess& child() { return *child_; }
  // stops it with SIGTERM; the exit code
  int Stop() {
    child_->Signal(SIGTERM);
    return child_->Wait(10.0);
  }
  const std::filesystem::path& report() const { return report_; }

 private:
  std::filesystem::path report_;
  std::unique_ptr<testing::PneumarmProcess> child_;
  int port_ = 0;
};

}  // namespace pneumarm::emulator::proc
