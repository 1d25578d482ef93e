#include "pneumarm/render/frame_schedule.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "pneumarm/input_error.hpp"

namespace pneumarm::render {
namespace {

// a row within this of a frame's time counts as at that time [s]: the rows' times are
// sums of the control period and carry rounding
constexpr double kTimeTolerance_s = 1e-9;
// slack of the range check [s]
constexpr double kSpanTolerance_s = 1e-6;

std::string Seconds(double t_s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g s", t_s);
  return text;
}

}  // namespace

int FrameTimes::count() const {
  const double n = std::round((to_s - from_s) * fps);
  return n > 0.0 ? static_cast<int>(n) : 0;
}

double FrameTimes::time(int k) const { return from_s + static_cast<double>(k) / fps; }

RunSpan SpanOfRows(const std::vector<io::LogRow>& rows, const std::string& origin) {
  if (rows.size() < 2) {
    throw InputError(origin + ": the log has " + std::to_string(rows.size()) +
                     " rows; a video needs at least two");
  }
  const double period_s = rows.back().t_s - rows[rows.size() - 2].t_s;
  return {rows.front().t_s, rows.back().t_s + period_s};
}

void CheckTimeInSpan(const std::string& option, double t_s, const RunSpan& span) {
  // written so that NaN is outside too
  if (!(t_s >= span.begin_s - kSpanTolerance_s && t_s <= span.end_s + kSpanTolerance_s)) {
    throw OptionError("", option,
                      Seconds(t_s) + ": outside the run, which spans " + Seconds(span.begin_s) +
                          " .. " + Seconds(span.end_s));
  }
}

void CheckFrameTimes(const FrameTimes& times, const RunSpan& span) {
  if (times.fps < 1 || times.fps > kMaxFps) {
    throw OptionError("", "fps",
                      std::to_string(times.fps) + ": expected 1.." + std::to_string(kMaxFps));
  }
  if (!(times.from_s < times.to_s)) {
    throw OptionError(
        "", "to_s",
        Seconds(times.to_s) + ": must come after the first frame's time, " + Seconds(times.from_s));
  }
  CheckTimeInSpan("from_s", times.from_s, span);
  CheckTimeInSpan("to_s", times.to_s, span);
  if (times.count() < 1) {
    throw InputError("time range " + Seconds(times.from_s) + " .. " + Seconds(times.to_s) +
                     " is shorter than one frame at " + std::to_string(times.fps) + " fps");
  }
}

FrameSequencer::FrameSequencer(const FrameTimes& times, Emit emit)
    : times_(times), count_(times.count()), emit_(std::move(emit)) {}

void FrameSequencer::Add(const io::LogRow& row) {
  if (have_row_ && row.t_s < last_row_.t_s) {
    throw InputError("FrameSequencer: rows must come in increasing time");
  }
  // frames before this row show the previous one (or this one, before the first row)
  while (next_frame_ < count_ && row.t_s > times_.time(next_frame_) + kTimeTolerance_s) {
    emit_(next_frame_, have_row_ ? last_row_ : row);
    ++next_frame_;
  }
  last_row_ = row;
  have_row_ = true;
}

void FrameSequencer::Finish() {
  if (!have_row_) return;
  while (next_frame_ < count_) {
    emit_(next_frame_, last_row_);
    ++next_frame_;
  }
}

}  // namespace pneumarm::render
