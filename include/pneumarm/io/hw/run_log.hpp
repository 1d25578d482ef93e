#pragma once
// The log of a run, the same for `run` and `deploy`: one row per control period, the
// control cycle's Telemetry beside what only a simulated plant knows (its true state),
// written as DIR/log.csv and read back (for replays, reports and identification).

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "pneumarm/control/control_cycle.hpp"

namespace pneumarm::io {

// what a simulated plant knows beyond its sensors (NaN from hardware)
struct PlantTruth {
  double y_true_m = std::numeric_limits<double>::quiet_NaN();  // true piston position
  double q2_m = std::numeric_limits<double>::quiet_NaN();      // joint 2 (vertical slide)
  double q5_rad = std::numeric_limits<double>::quiet_NaN();    // joint 5 (gripper roll)
};

// one control period, sampled at its start: the cycle's telemetry and the plant's truth
// (columns in docs/metrics.md; `me_external_kg` is the log's mE_mujoco)
struct LogRow : control::Telemetry, PlantTruth {};

// the log row of one period: the only place a row is built
LogRow MakeLogRow(const control::Telemetry& telemetry, const PlantTruth& truth) noexcept;

// the memory a run's log may take [bytes]: 256 MiB, one LogRow per control period
// (an assumption sized for an ordinary PC running several runs at once: 53 min at
// 1.8 ms per run); it bounds an experiment's duration_s and deploy --duration
inline constexpr double kMaxLogBytes = 256.0 * 1024.0 * 1024.0;

// the longest run [s] whose log fits in kMaxLogBytes at control period `period_s` [s]
double MaxLogDuration_s(double period_s);

// why a run of `duration_s` [s] cannot be logged at `period_s` (shorter than one
// period, not finite, or beyond MaxLogDuration_s), or "" when it can
std::string LogDurationProblem(double duration_s, double period_s);

// the CSV header, in column order
const std::vector<std::string>& LogColumns();

// the row's field of each column of LogColumns(), in the same order
const std::vector<double LogRow::*>& LogFields();

// writes rows to `file` through a temporary name renamed when complete
void WriteLogCsv(const std::filesystem::path& file, const std::vector<LogRow>& rows);

// the CSV text of one row (no newline), as WriteLogCsv writes it
std::string FormatLogRow(const LogRow& row);

// reads a log written by WriteLogCsv; throws InputError naming the file and line
std::vector<LogRow> ReadLogCsv(const std::filesystem::path& file);

}  // namespace pneumarm::io
