#pragma once
// The figures of merit of one run, in the paper's units (mm, V, V/s), computed from
// its log and the reference of joint 1. With e = y_d - y (measured) per row:
//  - plateau: a maximal stretch where the reference is constant (adjacent constant
//    segments of equal value and the holds before and after the trajectory merge);
//    its part covered by the log is used only if it lasts >= kSteadyStateWindow_s
//  - steady-state error (Table 3's columns): max and mean |e| over the rows in the last
//    kSteadyStateWindow_s of each used plateau that follows a move (the paper's "steady
//    state" after a positioning), those windows pooled; a run without a move: over its
//    starting plateau's window. The starting plateau(s), where the run begins at rest
//    exactly on target before any move, are reported apart and not pooled: they measure
//    the start, not a positioning. Beside the after-move windows: the creep rate, the
//    least-squares slope of e over each window, |slope| averaged over the windows [mm/s]
//    (an unfinished settling shows as a rate, a settled piston as ~0), and the window's
//    max |e| over its mean |e|, averaged over the windows (1 for a frozen offset; a
//    piston that hunts or is dithered by noise gives more)
//  - tracking error: max, mean and RMS of |e| over the rows in moving (non-constant)
//    segments, all moves pooled
//  - chattering: total variation of u per second, sum_k |u_k - u_(k-1)| / (t_last -
//    t_first), and the share of the power of u - mean(u) above kChatteringCutoff_hz
//    (DFT of the whole log, spectrum.hpp, at the mean sample rate)
// A row at t_k stands for the period [t_k, t_(k+1)); it belongs to the segment whose
// half-open span [t_begin, t_end) holds t_k. Undefined figures (no plateau long
// enough, no moving row) are NaN and null in JSON.

#include <cstddef>
#include <filesystem>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "pneumarm/control/trajectory.hpp"
#include "pneumarm/io/hw/run_log.hpp"

namespace pneumarm::experiment {

// length of the steady-state window at the end of each plateau [s]
inline constexpr double kSteadyStateWindow_s = 1.0;
// frequency above which the power of u counts as chattering [Hz]
inline constexpr double kChatteringCutoff_hz = 10.0;

// |e| over one window of the log: the end of a plateau or one move
struct SegmentError {
  bool moving = false;         // a move (else the steady-state window of a plateau)
  double t_begin_s = 0.0;      // the window [t_begin_s, t_end_s) the rows were taken from
  double t_end_s = 0.0;
  std::size_t samples = 0;     // rows in the window
  double max_abs_e_mm = 0.0;
  double mean_abs_e_mm = 0.0;
};

// the metrics of one run
struct RunMetrics {
  std::size_t rows = 0;
  double duration_s = 0.0;            // t_last - t_first
  double steady_state_max_mm = 0.0;   // max |e|, last second of the after-move plateaus
  double steady_state_avg_mm = 0.0;   // mean |e|, same rows
  std::size_t plateaus_used = 0;
  double starting_plateau_max_mm = 0.0;     // max |e|, windows before the first move
  double starting_plateau_avg_mm = 0.0;     // mean |e|, same rows
  double after_move_steady_state_max_mm = 0.0;  // max |e|, windows after a move
  double after_move_steady_state_avg_mm = 0.0;  // mean |e|, same rows
  double creep_rate_mm_per_s = 0.0;         // mean |de/dt| fitted per after-move window
  double window_max_over_mean = 0.0;        // mean over after-move windows of max / mean |e|
  double tracking_max_mm = 0.0;       // max |e| on the moving segments
  double tracking_avg_mm = 0.0;       // mean |e|, same rows
  double tracking_rms_mm = 0.0;       // sqrt(mean e^2), same rows
  std::size_t moves_used = 0;
  double chattering_v_per_s = 0.0;    // total variation of u per second
  double u_power_share_above_10hz = 0.0;  // in [0, 1]
  double u_max_abs_v = 0.0;           // max |u|
  std::vector<SegmentError> segments;  // per window, in time order
};

// the metrics of `rows` (at least 2, times strictly increasing) against the reference
// of joint 1 they tracked; throws InputError for a log that breaks those conditions
RunMetrics ComputeMetrics(const std::vector<io::LogRow>& rows,
                          const control::Trajectory& joint1_reference);

// the metrics as JSON (figures first, then "segments"), NaN as null
nlohmann::ordered_json MetricsToJson(const RunMetrics& metrics);

// writes MetricsToJson(metrics) to `file` (e.g. DIR/metrics.json) atomically
void WriteMetricsJson(const std::filesystem::path& file, const RunMetrics& metrics);

// a run's folder (`pneumarm run --out`, a reproduction's runs/<name>/): dir/log.csv (the
// rows, io::WriteLogCsv) and dir/metrics.json (WriteMetricsJson), each atomically
void WriteRunFiles(const std::filesystem::path& dir, const std::vector<io::LogRow>& rows,
                   const RunMetrics& metrics);

}  // namespace pneumarm::experiment
