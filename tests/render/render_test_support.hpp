#pragma once
// Helpers of the render tests: a scratch folder, a subprocess with its output, the
// arm in a pose from a synthetic log row.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "../support/run_command.hpp"
#include "pneumarm/io/hw/run_log.hpp"

namespace pneumarm::render::testing {

// a fresh empty folder under the system's temporary directory, removed at exit
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("pneumarm_render_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& file) const { return path_ / file; }
  // names of the files in the folder
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path_)) {
      names.push_back(e.path().filename().string());
    }
    return names;
  }

 private:
  std::filesystem::path path_;
};

using pneumarm::testing::CommandResult;
using pneumarm::testing::RunCommand;

// a row with the arm at piston position y [m] and joints 3, 4 at q3 [m], q4 [rad]
inline io::LogRow PoseRow(double t_s, double y_m, double q3_m, double q4_rad) {
  io::LogRow row;
  row.t_s = t_s;
  row.y_true_m = y_m;
  row.y_m = y_m;
  row.y_d_m = y_m + 1e-3;
  row.e_m = 1e-3;
  row.u_v = 0.5;
  row.q3_m = q3_m;
  row.q4_rad = q4_rad;
  row.me_steiner_kg = 134.0;
  return row;
}

}  // namespace pneumarm::render::testing
