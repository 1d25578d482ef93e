// Frame times and the row each frame shows: the sequencer, fed rows one by one,
// agrees with a binary search over the whole log (the row at or before each frame
// time), and bad time ranges are refused with the run's span in the message.

#include "pneumarm/render/frame_schedule.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pneumarm/input_error.hpp"

namespace pneumarm::render {
namespace {

// rows every `period_s` from 0, with t_s accumulated as a running sum (as a
// simulation's clock is) and y_true_m numbering them
std::vector<io::LogRow> Rows(int n, double period_s) {
  std::vector<io::LogRow> rows(n);
  double t = 0.0;
  for (int i = 0; i < n; ++i) {
    rows[i].t_s = t;
    rows[i].y_true_m = i;
    t += period_s;
  }
  return rows;
}

// the row at or just before t (to within the sequencer's tolerance), by binary search
int RowAtOrBefore(const std::vector<io::LogRow>& rows, double t_s) {
  const auto after = std::upper_bound(rows.begin(), rows.end(), t_s + 1e-9,
                                      [](double t, const io::LogRow& r) { return t < r.t_s; });
  return std::max(0, static_cast<int>(after - rows.begin()) - 1);
}

std::vector<int> Sequence(const std::vector<io::LogRow>& rows, const FrameTimes& times) {
  std::vector<int> shown;
  FrameSequencer sequencer(times, [&](int frame, const io::LogRow& row) {
    EXPECT_EQ(frame, static_cast<int>(shown.size()));
    shown.push_back(static_cast<int>(row.y_true_m));
  });
  for (const auto& row : rows) sequencer.Add(row);
  sequencer.Finish();
  EXPECT_EQ(sequencer.emitted(), times.count());
  return shown;
}

TEST(FrameTimes, CountsAndTimes) {
  const FrameTimes times{2.0, 4.5, 30};
  EXPECT_EQ(times.count(), 75);
  EXPECT_DOUBLE_EQ(times.time(0), 2.0);
  EXPECT_DOUBLE_EQ(times.time(30), 3.0);
  EXPECT_EQ((FrameTimes{1.0, 1.0, 30}).count(), 0);
  EXPECT_EQ((FrameTimes{0.0, 60.0, 30}).count(), 1800);
}

TEST(FrameSequencer, AgreesWithABinarySearchOverTheLog) {
  // the paper's 1.8 ms period against 30 and 24 fps: frame times fall between rows,
  // and every 3rd (30 fps: 60 ms = 33.3 periods) lands close to one
  const auto rows = Rows(3000, 1.8e-3);
  for (const FrameTimes& times : {FrameTimes{0.0, 5.0, 30}, FrameTimes{0.5, 5.3, 24},
                                  FrameTimes{1.0, 2.0, 60}}) {
    const std::vector<int> shown = Sequence(rows, times);
    ASSERT_EQ(static_cast<int>(shown.size()), times.count());
    for (int k = 0; k < times.count(); ++k) {
      EXPECT_EQ(shown[k], RowAtOrBefore(rows, times.time(k))) << "frame " << k;
    }
  }
}

TEST(FrameSequencer, ARowExactlyAtAFrameTimeIsShown) {
  // rows every 1/30 s, accumulated: their times carry rounding of ~1e-16 s
  const auto rows = Rows(100, 1.0 / 30.0);
  const std::vector<int> shown = Sequence(rows, FrameTimes{0.0, 3.0, 30});
  for (int k = 0; k < 90; ++k) EXPECT_EQ(shown[k], k);
}

TEST(FrameSequencer, TheLastRowStandsUntilTheEnd) {
  const auto rows = Rows(10, 0.1);  // 0 .. 0.9 s
  const std::vector<int> shown = Sequence(rows, FrameTimes{0.0, 1.0, 20});
  ASSERT_EQ(shown.size(), 20u);
  EXPECT_EQ(shown[19], 9);  // t = 0.95 s
  EXPECT_EQ(shown[18], 9);  // t = 0.90 s
  EXPECT_EQ(shown[17], 8);  // t = 0.85 s
}

TEST(FrameSequencer, RefusesRowsOutOfOrder) {
  FrameSequencer sequencer(FrameTimes{0.0, 1.0, 10}, [](int, const io::LogRow&) {});
  io::LogRow row;
  row.t_s = 0.5;
  sequencer.Add(row);
  row.t_s = 0.4;
  EXPECT_THROW(sequencer.Add(row), InputError);
}

TEST(CheckFrameTimes, RefusesRangesOutsideTheRun) {
  const auto rows = Rows(1001, 1e-2);  // 0 .. 10 s, the log spans 0 .. 10.01 s
  const RunSpan span = SpanOfRows(rows, "log.csv");
  EXPECT_DOUBLE_EQ(span.begin_s, 0.0);
  EXPECT_NEAR(span.end_s, 10.01, 1e-12);
  EXPECT_NO_THROW(CheckFrameTimes({0.0, 10.0, 30}, span));
  EXPECT_NO_THROW(CheckFrameTimes({9.0, 10.01, 30}, span));
  try {
    CheckFrameTimes({5.0, 12.0, 30}, span);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("0 s .. 10.01 s"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CheckFrameTimes({-1.0, 2.0, 30}, span), InputError);
  EXPECT_THROW(CheckFrameTimes({3.0, 2.0, 30}, span), InputError);
  EXPECT_THROW(CheckFrameTimes({3.0, 3.01, 30}, span), InputError);  // under one frame
  try {
    CheckFrameTimes({0.0, 2.0, 0}, span);
    FAIL() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.option(), "fps");  // RenderOptions' field, for a front end to name its flag
  }
  EXPECT_THROW(SpanOfRows(Rows(1, 1e-2), "log.csv"), InputError);
}

TEST(CheckTimeInSpan, RefusesNanAndInfinity) {
  const RunSpan span{0.0, 10.0};
  EXPECT_NO_THROW(CheckTimeInSpan("--frame", 5.0, span));
  EXPECT_THROW(CheckTimeInSpan("--frame", std::nan(""), span), InputError);
  EXPECT_THROW(CheckTimeInSpan("--frame", INFINITY, span), InputError);
  EXPECT_THROW(CheckTimeInSpan("--frame", -INFINITY, span), InputError);
}

}  // namespace
}  // namespace pneumarm::render
