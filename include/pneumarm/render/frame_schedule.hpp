#pragma once
// Which log row each video frame shows: frame k stands at t_k = from + k / fps, and
// shows the row at or just before t_k. The rows arrive one by one in time order,
// from a running simulation or from a log file alike, so both give the same frames.

#include <functional>
#include <string>
#include <vector>

#include "pneumarm/io/hw/run_log.hpp"

namespace pneumarm::render {

// highest accepted frame rate [frames/s]
inline constexpr int kMaxFps = 240;

// the frame times of a clip: t_k = from_s + k / fps for k = 0 .. count() - 1
struct FrameTimes {
  double from_s = 0.0;  // first frame [s]
  double to_s = 0.0;    // end of the clip [s], exclusive
  int fps = 30;         // frames per second

  // round((to - from) fps), at least 0
  int count() const;
  // t_k [s]
  double time(int k) const;
};

// the time a run covers [s]
struct RunSpan {
  double begin_s = 0.0;
  double end_s = 0.0;
};

// the span of a log: [first row's t, last row's t + one control period); throws
// InputError naming `origin` if the log has fewer than two rows
RunSpan SpanOfRows(const std::vector<io::LogRow>& rows, const std::string& origin);

// throws OptionError "<option> <t>: outside the run, which spans .." unless t_s lies
// within `span` (to within a microsecond); `option` names the field or flag of t_s
void CheckTimeInSpan(const std::string& option, double t_s, const RunSpan& span);

// throws InputError unless from < to and [from, to] lies within `span` (to within a
// microsecond) and fps is in 1..kMaxFps; an OptionError naming RenderOptions' field
// (fps, from_s, to_s) where one value is to blame
void CheckFrameTimes(const FrameTimes& times, const RunSpan& span);

// hands each frame its row as the rows come in
class FrameSequencer {
 public:
  // called once per frame, in frame order, with the frame's index and row
  using Emit = std::function<void(int frame, const io::LogRow& row)>;

  FrameSequencer(const FrameTimes& times, Emit emit);

  // the next row; rows must come in increasing time
  void Add(const io::LogRow& row);
  // emits the frames still due (the last row stands until the clip's end)
  void Finish();

  // frames emitted so far
  int emitted() const { return next_frame_; }

 private:
  FrameTimes times_;
  int count_;
  Emit emit_;
  int next_frame_ = 0;
  bool have_row_ = false;
  io::LogRow last_row_;
};

}  // namespace pneumarm::render
