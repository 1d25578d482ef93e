#pragma once
// The log of a run: one row per control period, written as DIR/log.csv and read back
// (for replays and reports).

#include <filesystem>
#include <string>
#include <vector>

namespace pneumarm::experiment {

// one control period, sampled at its start
struct LogRow {
  double t_s = 0.0;
  double y_d_m = 0.0;        // desired piston position
  double y_m = 0.0;          // measured piston position (what the controller saw)
  double e_m = 0.0;          // y_d - y
  double u_v = 0.0;          // valve command sent for this period
  double p1_pa = 0.0;        // measured chamber A pressure (absolute)
  double p2_pa = 0.0;        // measured chamber B pressure (absolute)
  double me_steiner_kg = 0.0;  // Steiner-law equivalent mass at the measured q3, q4
  double me_mujoco_kg = 0.0;   // MuJoCo's M[0,0] / R_p^2
  double q3_m = 0.0;
  double q3_d_m = 0.0;
  double q4_rad = 0.0;
  double q4_d_rad = 0.0;
  double kp_v_per_m = 0.0;     // gains in use this period
  double kv_v_s_per_m = 0.0;
  double ka_v_s2_per_m = 0.0;
  // beyond the paper's signals: the true state, for replays and diagnostics
  double y_true_m = 0.0;
  double q2_m = 0.0;
  double q5_rad = 0.0;
};

// the CSV header, in column order
const std::vector<std::string>& LogColumns();

// writes rows to `file` through a temporary name renamed when complete
void WriteLogCsv(const std::filesystem::path& file, const std::vector<LogRow>& rows);

// the CSV text of one row (no newline), as WriteLogCsv writes it
std::string FormatLogRow(const LogRow& row);

// reads a log written by WriteLogCsv; throws InputError naming the file and line
std::vector<LogRow> ReadLogCsv(const std::filesystem::path& file);

}  // namespace pneumarm::experiment
