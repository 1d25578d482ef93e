#pragma once
// Runs a shell command (or the built pneumarm program) and collects its exit code and
// its standard output, byte for byte (binary output such as raw video frames included).

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace pneumarm::testing {

struct CommandResult {
  int exit_code = -1;  // -1 when it did not exit normally
  std::string out;     // standard output (add " 2>&1" to the command for stderr too)
};

inline CommandResult RunCommand(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> chunk{};
  std::size_t n = 0;
  while ((n = std::fread(chunk.data(), 1, chunk.size(), pipe)) > 0)
    result.out.append(chunk.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// the built program with `args`; `out` holds its stdout and stderr
inline CommandResult RunPneumarm(const std::string& args) {
  return RunCommand(std::string(PNEUMARM_BINARY_DIR "/bin/pneumarm ") + args + " 2>&1");
}

}  // namespace pneumarm::testing
