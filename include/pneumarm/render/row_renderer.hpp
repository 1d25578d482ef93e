#pragma once
// Log rows to frames: the one path of live and replayed videos and of stills. Each
// row arriving is posed (ArmFrame), and each frame time takes the row at or just
// before it (FrameSequencer), is rendered with its overlay and handed to a sink.

#include <mujoco/mujoco.h>

#include <functional>
#include <string>

#include "pneumarm/io/hw/run_log.hpp"
#include "pneumarm/render/arm_frame.hpp"
#include "pneumarm/render/frame_schedule.hpp"
#include "pneumarm/render/offscreen_renderer.hpp"
#include "pneumarm/sim/arm_layout.hpp"
#include "pneumarm/sim/model.hpp"

namespace pneumarm::render {

// joint-1 angle [rad] at piston position y [m] (sim::ArmModel::Joint1Angle)
using Joint1Map = std::function<double(double y_m)>;
// receives each rendered frame, in order; the image is valid during the call
using FrameSink = std::function<void(int frame, const Image& image)>;

// a run's rows to frames: pose, schedule, render, hand over; one thread
class RowRenderer {
 public:
  // `m` must outlive the renderer; `origin` (the model file) names it in errors;
  // `controller_name` is shown in the overlay. Throws InputError for a bad camera or
  // size before any GL work.
  RowRenderer(const mjModel* m, const sim::ArmLayout& layout, Joint1Map joint1,
              const std::string& origin, const RendererSettings& view, const FrameTimes& times,
              std::string controller_name, FrameSink sink);

  // the next row of the run (increasing time); renders the frames it completes
  void Add(const io::LogRow& row);
  // renders the frames still due
  void Finish();

  // renders `row` now, outside the frame schedule (stills)
  const Image& RenderRow(const io::LogRow& row);

  // frames handed to the sink so far
  int frames() const { return sequencer_.emitted(); }

 private:
  Joint1Map joint1_;
  ArmFrame arm_;
  OffscreenRenderer renderer_;
  sim::Data data_;
  std::string controller_name_;
  FrameSink sink_;
  FrameSequencer sequencer_;
};

}  // namespace pneumarm::render
