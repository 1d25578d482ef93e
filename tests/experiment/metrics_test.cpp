#include "pneumarm/experiment/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "pneumarm/input_error.hpp"
#include "pneumarm/control/table2.hpp"

namespace pneumarm::experiment {
namespace {

constexpr double kPi = 3.14159265358979323846;
// a binary fraction, so that every segment boundary of Table 2 falls on a row
constexpr double kDt_s = 1.0 / 512.0;

using control::Trajectory;
using control::TrajectorySegment;

// rows every kDt_s over [0, duration_s), e and u given as functions of t
template <typename ErrorFn, typename ValveFn>
std::vector<io::LogRow> Synthetic(const Trajectory& ref, double duration_s, ErrorFn e_m, ValveFn u_v) {
  std::vector<io::LogRow> rows;
  const auto n = static_cast<std::size_t>(std::llround(duration_s / kDt_s));
  for (std::size_t k = 0; k < n; ++k) {
    io::LogRow r;
    r.t_s = static_cast<double>(k) * kDt_s;
    r.y_d_m = ref.Sample(r.t_s).position;
    r.e_m = e_m(r.t_s);
    r.y_m = r.y_d_m - r.e_m;
    r.u_v = u_v(r.t_s);
    rows.push_back(r);
  }
  return rows;
}

// Table 2's moves start at these times and last 3 s
constexpr double kMoveStarts_s[] = {10.0, 23.0, 36.0, 49.0};
constexpr double kMove_s = 3.0;
constexpr double kPlateauError_m = 0.3e-3;
constexpr double kEarlyPlateauError_m = 2.0e-3;
constexpr double kMoveAmplitude_m = 5.0e-3;

// 0.3 mm (alternating sign per plateau) in the last second of every plateau, 2 mm
// before it, and a half sine of 5 mm over each move
double KnownError(double t) {
  for (int i = 0; i < 4; ++i) {
    const double t0 = kMoveStarts_s[i];
    if (t >= t0 && t < t0 + kMove_s) {
      return (i % 2 ? -1.0 : 1.0) * kMoveAmplitude_m * std::sin(kPi * (t - t0) / kMove_s);
    }
  }
  // the end of the plateau holding t: the next move's start, or 60 s
  double plateau_end = 60.0;
  for (double t0 : kMoveStarts_s) {
    if (t < t0) {
      plateau_end = t0;
      break;
    }
  }
  const double sign = std::fmod(plateau_end, 2.0) < 1.0 ? 1.0 : -1.0;
  return t >= plateau_end - 1.0 ? sign * kPlateauError_m : kEarlyPlateauError_m;
}

// a 4 Hz square wave of +-1.5 V about 0.7 V: 128 rows per period
constexpr double kSquareOffset_v = 0.7;
constexpr double kSquareAmplitude_v = 1.5;
constexpr int kSquarePeriodRows = 128;
double SquareWave(double t) {
  const auto k = static_cast<long>(std::llround(t / kDt_s));
  return kSquareOffset_v +
         ((k % kSquarePeriodRows) < kSquarePeriodRows / 2 ? kSquareAmplitude_v : -kSquareAmplitude_v);
}

TEST(Metrics, KnownErrorProfileOnTable2) {
  const Trajectory ref = control::Table2Joint1();
  const auto rows = Synthetic(ref, 60.0, KnownError, SquareWave);
  const RunMetrics m = ComputeMetrics(rows, ref);

  EXPECT_EQ(m.rows, rows.size());
  EXPECT_DOUBLE_EQ(m.duration_s, 60.0 - kDt_s);
  // five plateaus (0-10, 13-23, 26-36, 39-49, 52-60 s), the 2 mm before their last
  // second excluded
  EXPECT_EQ(m.plateaus_used, 5u);
  EXPECT_NEAR(m.steady_state_max_mm, 0.3, 1e-12);
  EXPECT_NEAR(m.steady_state_avg_mm, 0.3, 1e-12);
  // the starting plateau (0-10 s) apart from the four that follow a move; all hold a
  // constant 0.3 mm in their window, so no creep
  EXPECT_NEAR(m.starting_plateau_avg_mm, 0.3, 1e-12);
  EXPECT_NEAR(m.after_move_steady_state_max_mm, 0.3, 1e-12);
  EXPECT_NEAR(m.after_move_steady_state_avg_mm, 0.3, 1e-12);
  EXPECT_NEAR(m.creep_rate_mm_per_s, 0.0, 1e-12);
  // half sines: max a, mean 2a/pi, RMS a/sqrt(2); N = 1536 rows per move sample the
  // mean as (2a/pi)(1 + pi^2/(12 N^2)), 3.5e-7 relative, and the RMS exactly
  EXPECT_EQ(m.moves_used, 4u);
  EXPECT_NEAR(m.tracking_max_mm, 5.0, 1e-9);
  EXPECT_NEAR(m.tracking_avg_mm, 5.0 * 2.0 / kPi, 1e-5);
  EXPECT_NEAR(m.tracking_rms_mm, 5.0 / std::sqrt(2.0), 1e-9);

  // the windows, in time order: plateau end, move, ..., plateau end
  ASSERT_EQ(m.segments.size(), 9u);
  EXPECT_FALSE(m.segments[0].moving);
  EXPECT_DOUBLE_EQ(m.segments[0].t_begin_s, 9.0);
  EXPECT_DOUBLE_EQ(m.segments[0].t_end_s, 10.0);
  EXPECT_EQ(m.segments[0].samples, 512u);
  EXPECT_TRUE(m.segments[1].moving);
  EXPECT_DOUBLE_EQ(m.segments[1].t_begin_s, 10.0);
  EXPECT_EQ(m.segments[1].samples, 3u * 512u);
  EXPECT_DOUBLE_EQ(m.segments[8].t_begin_s, 59.0);
  EXPECT_DOUBLE_EQ(m.segments[8].t_end_s, 60.0);

  // square wave: 240 whole periods, 479 steps of 3 V
  EXPECT_NEAR(m.chattering_v_per_s, 479.0 * 2.0 * kSquareAmplitude_v / (60.0 - kDt_s), 1e-9);
  EXPECT_NEAR(m.u_max_abs_v, kSquareOffset_v + kSquareAmplitude_v, 1e-12);
  // a period-M square wave puts 4 / (M^2 sin^2(pi m / M)) of its power into each odd
  // harmonic m; at 4 Hz only the fundamental (m = 1 and M - 1) lies below 10 Hz
  const double m_rows = kSquarePeriodRows;
  const double below = 2.0 * 4.0 / (m_rows * m_rows * std::pow(std::sin(kPi / m_rows), 2));
  EXPECT_NEAR(m.u_power_share_above_10hz, 1.0 - below, 1e-9);
  // the continuous square wave's value, 1 - 8 / pi^2, as a sanity bound
  EXPECT_NEAR(m.u_power_share_above_10hz, 1.0 - 8.0 / (kPi * kPi), 1e-3);
}

// the error creeping at 0.02 mm/s toward zero in the windows after the moves and 0 at
// the start: the starting plateau reads 0, the others their mean, the creep its rate
TEST(Metrics, StartingPlateauApartAndCreepRateAfterTheMoves) {
  const Trajectory ref = control::Table2Joint1();
  auto error = [](double t) {
    if (t < 10.0) return 0.0;
    for (double t0 : kMoveStarts_s) {
      if (t >= t0 && t < t0 + kMove_s) return 1.0e-3;
    }
    // 0.5 mm falling by 0.02 mm/s from each plateau's start, in every window
    double start = 13.0;
    for (double t0 : kMoveStarts_s) {
      if (t >= t0 + kMove_s) start = t0 + kMove_s;
    }
    return 0.5e-3 - 0.2e-3 * (t - start) * 0.1;
  };
  const RunMetrics m = ComputeMetrics(Synthetic(ref, 60.0, error, SquareWave), ref);
  EXPECT_EQ(m.starting_plateau_max_mm, 0.0);
  EXPECT_EQ(m.starting_plateau_avg_mm, 0.0);
  // windows 22-23, 35-36, 48-49 (start + 9..10 s) and 59-60 (start 52 s: 7..8 s)
  EXPECT_NEAR(m.creep_rate_mm_per_s, 0.02, 1e-9);
  const double mean_3 = 0.5 - 0.02 * 9.5;  // mm, the three 10 s plateaus
  const double mean_last = 0.5 - 0.02 * 7.5;
  EXPECT_NEAR(m.after_move_steady_state_avg_mm, (3.0 * mean_3 + mean_last) / 4.0, 1e-4);
  // Table 3's steady state is the after-move windows' alone: the start's zeros, where
  // the run begins exactly on target, are not pooled into it
  EXPECT_EQ(m.steady_state_avg_mm, m.after_move_steady_state_avg_mm);
  EXPECT_EQ(m.steady_state_max_mm, m.after_move_steady_state_max_mm);
  EXPECT_NEAR(m.steady_state_max_mm, 0.5 - 0.02 * 7.0, 1e-4);
  // a creeping error over a window: max over mean is (0.5 - 0.14) / (0.5 - 0.15) for the
  // last window and 0.32 / 0.31 for the others, averaged over the four
  EXPECT_NEAR(m.window_max_over_mean, (3.0 * 0.32 / 0.31 + 0.36 / 0.35) / 4.0, 1e-3);
}

// a frozen offset gives a window max over mean of 1; a piston hunting about the target
// (a triangle wave of |e| between 0 and a) gives 2
TEST(Metrics, WindowMaxOverMeanTellsAFrozenOffsetFromHunting) {
  const Trajectory ref = control::Table2Joint1();
  const RunMetrics frozen = ComputeMetrics(
      Synthetic(ref, 60.0, [](double) { return 0.2e-3; }, SquareWave), ref);
  EXPECT_NEAR(frozen.window_max_over_mean, 1.0, 1e-12);
  const RunMetrics hunting = ComputeMetrics(
      Synthetic(ref, 60.0,
                [](double t) {
                  // |e| a triangle of 0.1 s period, 0..0.4 mm
                  const double phase = std::fmod(t, 0.1) / 0.1;
                  return 0.4e-3 * (phase < 0.5 ? 2.0 * phase : 2.0 - 2.0 * phase);
                },
                SquareWave),
      ref);
  EXPECT_NEAR(hunting.window_max_over_mean, 2.0, 0.02);
}

// a log of 0-30 s (as shorter runs give): the plateau cut at 30 s still has its
// last covered second, the moves after 30 s do not exist
TEST(Metrics, TruncatedRunUsesWhatItCovers) {
  const Trajectory ref = control::Table2Joint1();
  const auto rows = Synthetic(
      ref, 30.0, [](double t) { return t >= 29.0 && t < 30.0 ? 0.9e-3 : KnownError(t); },
      [](double) { return 0.0; });
  const RunMetrics m = ComputeMetrics(rows, ref);
  EXPECT_EQ(m.plateaus_used, 3u);
  EXPECT_EQ(m.moves_used, 2u);
  EXPECT_NEAR(m.steady_state_max_mm, 0.9, 1e-12);
  // the after-move windows 22-23 and 29-30 s; the starting plateau's 9-10 s apart
  EXPECT_NEAR(m.steady_state_avg_mm, (0.3 + 0.9) / 2.0, 1e-12);
  EXPECT_NEAR(m.starting_plateau_avg_mm, 0.3, 1e-12);
  EXPECT_NEAR(m.tracking_max_mm, 5.0, 1e-9);
  EXPECT_EQ(m.chattering_v_per_s, 0.0);
  EXPECT_EQ(m.u_power_share_above_10hz, 0.0);
}

// plateaus shorter than the window are left out; equal neighbours merge into one
TEST(Metrics, ShortPlateausSkippedEqualOnesMerged) {
  const Trajectory ref({TrajectorySegment::Plateau(0.0, 1.0, 0.1),
                        TrajectorySegment::Plateau(1.0, 2.0, 0.1),
                        TrajectorySegment::MinimumJerk(2.0, 3.0, 0.1, 0.2),
                        TrajectorySegment::Plateau(3.0, 3.5, 0.2),
                        TrajectorySegment::MinimumJerk(3.5, 4.5, 0.2, 0.1),
                        TrajectorySegment::Plateau(4.5, 6.0, 0.1)});
  const auto rows = Synthetic(
      ref, 6.0,
      [](double t) {
        if (t >= 3.0 && t < 3.5) return 10e-3;  // the short plateau: never counted
        if ((t >= 2.0 && t < 3.0) || (t >= 3.5 && t < 4.5)) return -1e-3;
        return t >= 1.0 && t < 2.0 ? 0.2e-3 : 0.4e-3;
      },
      [](double) { return 0.0; });
  const RunMetrics m = ComputeMetrics(rows, ref);
  EXPECT_EQ(m.plateaus_used, 2u);
  EXPECT_EQ(m.moves_used, 2u);
  // the after-move plateau's window (5-6 s); the merged starting plateau's (1-2 s) apart
  EXPECT_NEAR(m.steady_state_max_mm, 0.4, 1e-12);
  EXPECT_NEAR(m.steady_state_avg_mm, 0.4, 1e-12);
  EXPECT_NEAR(m.starting_plateau_avg_mm, 0.2, 1e-12);
  EXPECT_NEAR(m.tracking_max_mm, 1.0, 1e-12);
  EXPECT_NEAR(m.tracking_avg_mm, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.segments.front().t_begin_s, 1.0);
}

// a constant reference has no moves: tracking figures are NaN and null in JSON
TEST(Metrics, UndefinedFiguresAreNullInJson) {
  const Trajectory ref = Trajectory::Constant(0.225);
  const auto rows = Synthetic(ref, 3.0, [](double) { return -0.5e-3; },
                              [](double t) { return t < 1.0 ? 0.0 : 1.0; });
  const RunMetrics m = ComputeMetrics(rows, ref);
  EXPECT_TRUE(std::isnan(m.tracking_max_mm));
  EXPECT_NEAR(m.steady_state_max_mm, 0.5, 1e-12);
  // one step of 1 V over the run
  EXPECT_NEAR(m.chattering_v_per_s, 1.0 / (3.0 - kDt_s), 1e-12);

  const auto json = MetricsToJson(m);
  EXPECT_TRUE(json.at("tracking_max_mm").is_null());
  EXPECT_DOUBLE_EQ(json.at("steady_state_avg_mm").get<double>(), m.steady_state_avg_mm);
  EXPECT_EQ(json.at("segments").size(), 1u);

  const auto file = std::filesystem::path(::testing::TempDir()) / "pneumarm_metrics_test.json";
  WriteMetricsJson(file, m);
  std::ifstream in(file);
  EXPECT_EQ(nlohmann::ordered_json::parse(in), json);
  std::filesystem::remove(file);
}

// a run's folder: its rows in log.csv (read back row for row) and its metrics.json
TEST(Metrics, ARunsFilesHoldItsRowsAndItsMetrics) {
  const Trajectory ref = Trajectory::Constant(0.225);
  const auto rows = Synthetic(ref, 1.0, [](double t) { return 1e-3 * t; },
                              [](double t) { return t < 0.5 ? 0.0 : 1.0; });
  const RunMetrics m = ComputeMetrics(rows, ref);
  const auto dir = std::filesystem::path(::testing::TempDir()) / "pneumarm_run_files_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  WriteRunFiles(dir, rows, m);
  const std::vector<io::LogRow> back = io::ReadLogCsv(dir / "log.csv");
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(io::FormatLogRow(back[k]), io::FormatLogRow(rows[k])) << "row " << k;
  }
  std::ifstream in(dir / "metrics.json");
  EXPECT_EQ(nlohmann::ordered_json::parse(in), MetricsToJson(m));
  std::filesystem::remove_all(dir);
}

TEST(Metrics, RejectsBrokenLogs) {
  const Trajectory ref = Trajectory::Constant(0.0);
  EXPECT_THROW(ComputeMetrics({io::LogRow{}}, ref), InputError);
  std::vector<io::LogRow> rows(3);
  rows[1].t_s = 1.0;
  rows[2].t_s = 1.0;
  EXPECT_THROW(ComputeMetrics(rows, ref), InputError);
  rows[2].t_s = 2.0;
  rows[1].e_m = std::nan("");
  EXPECT_THROW(ComputeMetrics(rows, ref), InputError);
}

}  // namespace
}  // namespace pneumarm::experiment
