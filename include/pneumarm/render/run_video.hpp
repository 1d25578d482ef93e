#pragma once
// Videos and stills of a run, live (rendered while the simulation runs) or replayed
// from its log: both feed the log rows through the same RowRenderer, so both give
// the same frames byte for byte. `pneumarm render` and `pneumarm reproduce --video`
// call these.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pneumarm/config/output_target.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/io/hw/run_log.hpp"
#include "pneumarm/render/offscreen_renderer.hpp"
#include "pneumarm/render/row_renderer.hpp"
#include "pneumarm/render/video_encoder.hpp"
#include "pneumarm/sim/simulation.hpp"

namespace pneumarm::render {

// reports progress: frames done of the total
using ProgressReport = std::function<void(int done, int total)>;

// what to render and where
struct RenderOptions {
  RendererSettings view;         // camera, size, shadows, reflections
  int fps = 30;                  // video frame rate
  std::optional<double> from_s;  // first frame [s]; default: the run's start
  std::optional<double> to_s;    // end of the video [s]; default: the run's end
  std::filesystem::path out;     // the .mp4 (videos) or .png (stills)
  ProgressReport progress;       // called after each frame, if set
};

// what --out may replace: a video or a still of an earlier render (or any MP4 / PNG),
// each written under its extension
extern const config::OutputFileKind kMp4Video;
extern const config::OutputFileKind kPngImage;

// checks what can be checked before a run: the output's extension (`extension`,
// ".mp4" or ".png") and folder (exists, writable), the camera and the image size (and,
// for videos, the encoder's settings); throws InputError naming the bad option
void CheckRenderOptions(const RenderOptions& options, const sim::ArmModel& model,
                        const std::string& extension);

// the video's encoder settings for `options` (size and frame rate; the rest default)
VideoSettings VideoSettingsFor(const RenderOptions& options);

// the frame times of `options` over a run spanning `span`; throws InputError if the
// range lies outside it
FrameTimes FrameTimesFor(const RenderOptions& options, const RunSpan& span);

// renders the frames of logged rows, handing each to `sink`; returns the frame count
int RenderFrames(const RenderOptions& options, const std::vector<io::LogRow>& rows,
                 const sim::ArmModel& model, const std::string& controller_name,
                 const FrameSink& sink);

// runs `spec` on `model` and renders its frames while it runs; returns the run's rows
std::vector<io::LogRow> RenderLiveFrames(const RenderOptions& options,
                                                 const experiment::ExperimentSpec& spec,
                                                 const sim::ArmModel& model,
                                                 const FrameSink& sink);

// an H.264 MP4 of logged rows at options.out (written under a temporary name,
// renamed when complete). Bad options throw InputError before anything is written.
void RenderVideo(const RenderOptions& options, const std::vector<io::LogRow>& rows,
                 const sim::ArmModel& model, const std::string& controller_name);

// the same, rendered while `spec` runs on `model`; returns the run's rows
std::vector<io::LogRow> RenderLiveVideo(const RenderOptions& options,
                                                const experiment::ExperimentSpec& spec,
                                                const sim::ArmModel& model);

// a PNG at options.out of the row at or just before t_s; throws InputError if t_s
// lies outside the rows
void RenderStill(const RenderOptions& options, double t_s,
                 const std::vector<io::LogRow>& rows, const sim::ArmModel& model,
                 const std::string& controller_name);

}  // namespace pneumarm::render
