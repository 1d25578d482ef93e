#include "pneumarm/render/run_video.hpp"

#include <unistd.h>

#include "pneumarm/input_error.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/config/output_target.hpp"
#include "pneumarm/experiment/run_key.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/render/png_writer.hpp"

namespace pneumarm::render {
namespace {

// the one row renderer of a run's model
RowRenderer MakeRowRenderer(const RenderOptions& options, const sim::ArmModel& model,
                            const FrameTimes& times, const std::string& controller_name,
                            FrameSink sink) {
  return RowRenderer(
      model.mj(), model.layout(), [&model](double y_m) { return model.Joint1Angle(y_m); },
      model.file().string(), options.view, times, controller_name, std::move(sink));
}

// the sink with progress reports added
FrameSink WithProgress(const RenderOptions& options, int total, FrameSink sink) {
  if (!options.progress) return sink;
  return [progress = options.progress, total, sink = std::move(sink)](int frame,
                                                                       const Image& image) {
    sink(frame, image);
    progress(frame + 1, total);
  };
}


// feeds logged rows to `renderer`, stopping with config::Interrupted on a stop signal
void AddRows(RowRenderer& renderer, const std::vector<io::LogRow>& rows) {
  for (const io::LogRow& row : rows) {
    config::ThrowIfInterrupted();
    renderer.Add(row);
  }
}

}  // namespace

const config::OutputFileKind kMp4Video{"an MP4 video", 4, "ftyp", ".mp4"};
const config::OutputFileKind kPngImage{"a PNG image", 0, "\x89PNG\r\n\x1a\n", ".png"};

void CheckRenderOptions(const RenderOptions& options, const sim::ArmModel& model,
                        const std::string& extension) {
  const std::string what = extension == ".png" ? "a still" : "a video";
  if (options.out.extension() != extension) {
    throw OptionError("", "out",
                      "'" + options.out.string() + "': " + what + " is written as " + extension);
  }
  config::CheckOutputFile("out", options.out, extension == ".png" ? kPngImage : kMp4Video);
  const std::filesystem::path folder =
      options.out.parent_path().empty() ? std::filesystem::path(".") : options.out.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec) || ::access(folder.c_str(), W_OK) != 0) {
    throw OptionError("", "out",
                      "'" + options.out.string() + "': the folder " + folder.string() +
                          " does not exist or is not writable");
  }
  RequireCamera(model.mj(), options.view.camera, model.file().string());
  CheckImageSize(options.view.width_px, options.view.height_px);
  if (extension == ".mp4") CheckVideoSettings(VideoSettingsFor(options));
}

VideoSettings VideoSettingsFor(const RenderOptions& options) {
  VideoSettings video;
  video.width_px = options.view.width_px;
  video.height_px = options.view.height_px;
  video.fps = options.fps;
  return video;
}

FrameTimes FrameTimesFor(const RenderOptions& options, const RunSpan& span) {
  FrameTimes times;
  times.from_s = options.from_s.value_or(span.begin_s);
  times.to_s = options.to_s.value_or(span.end_s);
  times.fps = options.fps;
  CheckFrameTimes(times, span);
  return times;
}

int RenderFrames(const RenderOptions& options, const std::vector<io::LogRow>& rows,
                 const sim::ArmModel& model, const std::string& controller_name,
                 const FrameSink& sink) {
  const FrameTimes times = FrameTimesFor(options, SpanOfRows(rows, "the log"));
  RowRenderer renderer = MakeRowRenderer(options, model, times, controller_name,
                                         WithProgress(options, times.count(), sink));
  AddRows(renderer, rows);
  renderer.Finish();
  return renderer.frames();
}

std::vector<io::LogRow> RenderLiveFrames(const RenderOptions& options,
                                                 const experiment::ExperimentSpec& spec,
                                                 const sim::ArmModel& model,
                                                 const FrameSink& sink) {
  const FrameTimes times = FrameTimesFor(options, RunSpan{0.0, spec.duration_s});
  RowRenderer renderer =
      MakeRowRenderer(options, model, times,
                      experiment::ControllerLabel(experiment::ControllerName(spec.controller)),
                      WithProgress(options, times.count(), sink));
  std::vector<io::LogRow> rows = experiment::RunExperiment(
      spec, model, [&renderer](const io::LogRow& row) { renderer.Add(row); });
  renderer.Finish();
  return rows;
}

void RenderVideo(const RenderOptions& options, const std::vector<io::LogRow>& rows,
                 const sim::ArmModel& model, const std::string& controller_name) {
  CheckRenderOptions(options, model, ".mp4");
  FrameTimesFor(options, SpanOfRows(rows, "the log"));
  VideoEncoder encoder(options.out, VideoSettingsFor(options));
  RenderFrames(options, rows, model, controller_name,
               [&encoder](int, const Image& image) { encoder.Push(image); });
  config::ThrowIfInterrupted();
  encoder.Finish();
}

std::vector<io::LogRow> RenderLiveVideo(const RenderOptions& options,
                                                const experiment::ExperimentSpec& spec,
                                                const sim::ArmModel& model) {
  CheckRenderOptions(options, model, ".mp4");
  FrameTimesFor(options, RunSpan{0.0, spec.duration_s});
  VideoEncoder encoder(options.out, VideoSettingsFor(options));
  std::vector<io::LogRow> rows = RenderLiveFrames(
      options, spec, model, [&encoder](int, const Image& image) { encoder.Push(image); });
  config::ThrowIfInterrupted();
  encoder.Finish();
  return rows;
}

void RenderStill(const RenderOptions& options, double t_s,
                 const std::vector<io::LogRow>& rows, const sim::ArmModel& model,
                 const std::string& controller_name) {
  CheckRenderOptions(options, model, ".png");
  CheckTimeInSpan("t_s", t_s, SpanOfRows(rows, "the log"));
  // the one frame of a one-second clip at 1 fps starting at t_s
  const FrameTimes one{t_s, t_s + 1.0, 1};
  RowRenderer renderer = MakeRowRenderer(
      options, model, one, controller_name,
      [&options](int, const Image& image) { WritePng(options.out, image); });
  AddRows(renderer, rows);
  renderer.Finish();
}

}  // namespace pneumarm::render
