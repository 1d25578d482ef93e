#include "pneumarm/experiment/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "pneumarm/input_error.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/experiment/spectrum.hpp"

namespace pneumarm::experiment {
namespace {

constexpr double kMmPerM = 1000.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// slack on time comparisons [s], far below any control period
constexpr double kTimeSlack_s = 1e-9;

// a stretch of the reference: constant (a plateau) or moving
struct Interval {
  double t_begin_s;
  double t_end_s;
  bool moving;
  double value;  // the constant's value (plateaus only)
};

bool IsConstant(const control::TrajectorySegment& seg) {
  const double scale = std::max(1.0, std::abs(seg.coeffs[0]));
  for (std::size_t i = 1; i < seg.coeffs.size(); ++i) {
    if (std::abs(seg.coeffs[i]) > 1e-12 * scale) return false;
  }
  return true;
}

// the reference split into plateaus and moves over all time, equal neighbouring
// plateaus merged
std::vector<Interval> Split(const control::Trajectory& reference) {
  const auto& segments = reference.segments();
  std::vector<Interval> out;
  auto add_plateau = [&out](double begin, double end, double value) {
    if (!out.empty() && !out.back().moving &&
        std::abs(out.back().value - value) <= 1e-9 * std::max(1.0, std::abs(value))) {
      out.back().t_end_s = end;
      return;
    }
    out.push_back({begin, end, false, value});
  };
  add_plateau(-kInf, reference.begin_s(), reference.Sample(reference.begin_s()).position);
  for (const auto& seg : segments) {
    if (IsConstant(seg)) {
      add_plateau(seg.t_begin_s, seg.t_end_s, seg.coeffs[0]);
    } else {
      out.push_back({seg.t_begin_s, seg.t_end_s, true, 0.0});
    }
  }
  add_plateau(reference.end_s(), kInf, reference.Sample(reference.end_s()).position);
  return out;
}

// the rows with t in [t_begin_s, t_end_s), as an index range
std::pair<std::size_t, std::size_t> RowsIn(const std::vector<io::LogRow>& rows, double t_begin_s,
                                           double t_end_s) {
  auto by_time = [](const io::LogRow& r, double t) { return r.t_s < t; };
  const auto begin = std::lower_bound(rows.begin(), rows.end(), t_begin_s, by_time);
  const auto end = std::lower_bound(begin, rows.end(), t_end_s, by_time);
  return {static_cast<std::size_t>(begin - rows.begin()),
          static_cast<std::size_t>(end - rows.begin())};
}

// |e| statistics pooled over several windows [m]
struct ErrorPool {
  double max_abs = 0.0;
  double sum_abs = 0.0;
  double sum_sq = 0.0;
  std::size_t count = 0;

  void Add(double e) {
    max_abs = std::max(max_abs, std::abs(e));
    sum_abs += std::abs(e);
    sum_sq += e * e;
    ++count;
  }
  double MaxMm() const { return count ? max_abs * kMmPerM : kNaN; }
  double MeanMm() const { return count ? sum_abs / static_cast<double>(count) * kMmPerM : kNaN; }
  double RmsMm() const {
    return count ? std::sqrt(sum_sq / static_cast<double>(count)) * kMmPerM : kNaN;
  }
};

// pools rows [first, last) into `pool` and records the window
void AddWindow(const std::vector<io::LogRow>& rows, std::pair<std::size_t, std::size_t> range,
               bool moving, double t_begin_s, double t_end_s, ErrorPool& pool,
               std::vector<SegmentError>& segments) {
  ErrorPool window;
  for (std::size_t i = range.first; i < range.second; ++i) {
    window.Add(rows[i].e_m);
    pool.Add(rows[i].e_m);
  }
  segments.push_back({moving, t_begin_s, t_end_s, window.count, window.MaxMm(), window.MeanMm()});
}

// least-squares slope of e over rows [first, last) [m/s]; NaN for fewer than 2 rows
double ErrorSlope(const std::vector<io::LogRow>& rows, std::pair<std::size_t, std::size_t> range) {
  const std::size_t n = range.second - range.first;
  if (n < 2) return kNaN;
  double mean_t = 0.0;
  double mean_e = 0.0;
  for (std::size_t i = range.first; i < range.second; ++i) {
    mean_t += rows[i].t_s;
    mean_e += rows[i].e_m;
  }
  mean_t /= static_cast<double>(n);
  mean_e /= static_cast<double>(n);
  double s_te = 0.0;
  double s_tt = 0.0;
  for (std::size_t i = range.first; i < range.second; ++i) {
    s_te += (rows[i].t_s - mean_t) * (rows[i].e_m - mean_e);
    s_tt += (rows[i].t_s - mean_t) * (rows[i].t_s - mean_t);
  }
  return s_te / s_tt;
}

void CheckLog(const std::vector<io::LogRow>& rows) {
  if (rows.size() < 2) {
    throw InputError("run log: " + std::to_string(rows.size()) +
                     " rows, metrics need at least 2");
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const io::LogRow& r = rows[i];
    const std::string where = "run log: row " + std::to_string(i) + " (t = " +
                              std::to_string(r.t_s) + " s): ";
    if (!std::isfinite(r.t_s) || !std::isfinite(r.e_m) || !std::isfinite(r.u_v)) {
      throw InputError(where + "t, e and u must be finite numbers");
    }
    if (i > 0 && !(r.t_s > rows[i - 1].t_s)) {
      throw InputError(where + "times must increase strictly");
    }
  }
}

nlohmann::ordered_json Number(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

}  // namespace

RunMetrics ComputeMetrics(const std::vector<io::LogRow>& rows,
                          const control::Trajectory& joint1_reference) {
  CheckLog(rows);
  RunMetrics m;
  m.rows = rows.size();
  const double t_first = rows.front().t_s;
  const double t_last = rows.back().t_s;
  m.duration_s = t_last - t_first;
  // the last row stands for one more period
  const double t_run_end = t_last + (t_last - rows[rows.size() - 2].t_s);

  ErrorPool tracking;
  ErrorPool starting;
  ErrorPool after_move;
  double creep_sum = 0.0;
  std::size_t creep_windows = 0;
  double peak_ratio_sum = 0.0;
  std::size_t peak_ratio_windows = 0;
  for (const Interval& iv : Split(joint1_reference)) {
    const double begin = std::max(iv.t_begin_s, t_first);
    const double end = std::min(iv.t_end_s, t_run_end);
    if (!(end > begin)) continue;
    if (iv.moving) {
      const auto range = RowsIn(rows, begin, end);
      if (range.second == range.first) continue;
      AddWindow(rows, range, true, begin, end, tracking, m.segments);
      ++m.moves_used;
    } else if (end - begin >= kSteadyStateWindow_s - kTimeSlack_s) {
      const double window_begin = end - kSteadyStateWindow_s;
      const auto range = RowsIn(rows, window_begin, end);
      if (m.moves_used == 0) {
        AddWindow(rows, range, false, window_begin, end, starting, m.segments);
      } else {
        AddWindow(rows, range, false, window_begin, end, after_move, m.segments);
        const SegmentError& window = m.segments.back();
        if (window.samples > 0 && window.mean_abs_e_mm > 0.0) {
          peak_ratio_sum += window.max_abs_e_mm / window.mean_abs_e_mm;
          ++peak_ratio_windows;
        }
        const double slope = ErrorSlope(rows, range);
        if (std::isfinite(slope)) {
          creep_sum += std::abs(slope);
          ++creep_windows;
        }
      }
      ++m.plateaus_used;
    }
  }
  // Table 3's steady state: the plateaus after a move (a run starts at rest exactly on
  // target, so its starting plateau measures the start, not a positioning); a run
  // without a move has only its starting plateau(s)
  const ErrorPool& table3_steady = after_move.count > 0 ? after_move : starting;
  m.steady_state_max_mm = table3_steady.MaxMm();
  m.steady_state_avg_mm = table3_steady.MeanMm();
  m.starting_plateau_max_mm = starting.MaxMm();
  m.starting_plateau_avg_mm = starting.MeanMm();
  m.after_move_steady_state_max_mm = after_move.MaxMm();
  m.after_move_steady_state_avg_mm = after_move.MeanMm();
  m.window_max_over_mean =
      peak_ratio_windows ? peak_ratio_sum / static_cast<double>(peak_ratio_windows) : kNaN;
  m.creep_rate_mm_per_s =
      creep_windows ? creep_sum / static_cast<double>(creep_windows) * kMmPerM : kNaN;
  m.tracking_max_mm = tracking.MaxMm();
  m.tracking_avg_mm = tracking.MeanMm();
  m.tracking_rms_mm = tracking.RmsMm();

  double variation_v = 0.0;
  std::vector<double> u(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    u[i] = rows[i].u_v;
    m.u_max_abs_v = std::max(m.u_max_abs_v, std::abs(u[i]));
    if (i > 0) variation_v += std::abs(u[i] - u[i - 1]);
  }
  m.chattering_v_per_s = variation_v / m.duration_s;
  const double sample_rate_hz = static_cast<double>(rows.size() - 1) / m.duration_s;
  m.u_power_share_above_10hz = PowerShareAbove(u, sample_rate_hz, kChatteringCutoff_hz);
  return m;
}

nlohmann::ordered_json MetricsToJson(const RunMetrics& m) {
  nlohmann::ordered_json j;
  j["rows"] = m.rows;
  j["duration_s"] = Number(m.duration_s);
  j["steady_state_window_s"] = kSteadyStateWindow_s;
  j["steady_state_max_mm"] = Number(m.steady_state_max_mm);
  j["steady_state_avg_mm"] = Number(m.steady_state_avg_mm);
  j["plateaus_used"] = m.plateaus_used;
  j["starting_plateau_max_mm"] = Number(m.starting_plateau_max_mm);
  j["starting_plateau_avg_mm"] = Number(m.starting_plateau_avg_mm);
  j["after_move_steady_state_max_mm"] = Number(m.after_move_steady_state_max_mm);
  j["after_move_steady_state_avg_mm"] = Number(m.after_move_steady_state_avg_mm);
  j["creep_rate_mm_per_s"] = Number(m.creep_rate_mm_per_s);
  j["window_max_over_mean"] = Number(m.window_max_over_mean);
  j["tracking_max_mm"] = Number(m.tracking_max_mm);
  j["tracking_avg_mm"] = Number(m.tracking_avg_mm);
  j["tracking_rms_mm"] = Number(m.tracking_rms_mm);
  j["moves_used"] = m.moves_used;
  j["chattering_v_per_s"] = Number(m.chattering_v_per_s);
  j["chattering_cutoff_hz"] = kChatteringCutoff_hz;
  j["u_power_share_above_10hz"] = Number(m.u_power_share_above_10hz);
  j["u_max_abs_v"] = Number(m.u_max_abs_v);
  nlohmann::ordered_json segments = nlohmann::ordered_json::array();
  for (const SegmentError& s : m.segments) {
    nlohmann::ordered_json js;
    js["kind"] = s.moving ? "move" : "plateau_end";
    js["t_begin_s"] = Number(s.t_begin_s);
    js["t_end_s"] = Number(s.t_end_s);
    js["samples"] = s.samples;
    js["max_abs_e_mm"] = Number(s.max_abs_e_mm);
    js["mean_abs_e_mm"] = Number(s.mean_abs_e_mm);
    segments.push_back(std::move(js));
  }
  j["segments"] = std::move(segments);
  return j;
}

void WriteMetricsJson(const std::filesystem::path& file, const RunMetrics& metrics) {
  config::WriteFileAtomically(file, MetricsToJson(metrics).dump(2) + "\n");
}

void WriteRunFiles(const std::filesystem::path& dir, const std::vector<io::LogRow>& rows,
                   const RunMetrics& metrics) {
  io::WriteLogCsv(dir / "log.csv", rows);
  WriteMetricsJson(dir / "metrics.json", metrics);
}

}  // namespace pneumarm::experiment
