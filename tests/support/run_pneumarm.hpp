#pragma once
// Runs the built pneumarm program with arguments and collects its exit code and output.

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace pneumarm::testing {

struct CliResult {
  int exit_code = -1;  // -1 when it did not exit normally
  std::string out;     // stdout and stderr
};

inline CliResult RunPneumarm(const std::string& args) {
  const std::string command = std::string(PNEUMARM_BINARY_DIR "/bin/pneumarm ") + args + " 2>&1";
  CliResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) result.out += buffer;
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace pneumarm::testing
