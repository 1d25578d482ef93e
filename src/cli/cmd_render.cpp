// pneumarm render: an H.264 video (or one PNG still) of a run, rendered off-screen,
// live while the simulation runs or replayed from a run's log.

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "commands.hpp"
#include "output_options.hpp"
#include "set_option.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/experiment/run_key.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/render/run_video.hpp"

namespace pneumarm::cli {
namespace {

struct RenderCommand {
  std::string experiment;
  std::string out;
  std::string camera = "overview";
  std::string size = "640x480";
  int fps = 30;
  std::optional<double> from_s;
  std::optional<double> to_s;
  std::optional<double> frame_s;
  std::string replay;
  SetOption set;
  bool no_shadows = false;
  bool no_reflections = false;
};

// "WxH" -> width, height [px]
void ParseSize(const std::string& text, render::RendererSettings& view) {
  static const std::regex pattern(R"((\d{1,5})x(\d{1,5}))");
  std::smatch match;
  if (!std::regex_match(text, match, pattern)) {
    throw InputError("--size " + text +
                     ": expected WIDTHxHEIGHT in pixels, e.g. 640x480 or 1280x720");
  }
  view.width_px = std::stoi(match[1]);
  view.height_px = std::stoi(match[2]);
}

// a one-line bar on stderr, redrawn when the percentage changes
render::ProgressReport ProgressBar() {
  auto last_percent = std::make_shared<int>(-1);
  return [last_percent](int done, int total) {
    const int percent = total > 0 ? 100 * done / total : 100;
    if (percent == *last_percent) return;
    *last_percent = percent;
    constexpr int kWidth = 40;
    const int filled = kWidth * percent / 100;
    std::fprintf(stderr, "\rrender [%s%s] %3d%% %d/%d frames", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, ' ').c_str(), percent, done, total);
    if (done == total) std::fputc('\n', stderr);
    std::fflush(stderr);
  };
}

int RunRender(const RenderCommand& cmd) {
  // SIGINT / SIGTERM stop the run and the frames; the temporary video goes
  const config::InterruptionScope signals;
  const experiment::ExperimentSpec spec = experiment::LoadExperiment(cmd.experiment, cmd.set.Values());
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  const std::string controller =
      experiment::ControllerLabel(experiment::ControllerName(spec.controller));

  render::RenderOptions options;
  ParseSize(cmd.size, options.view);
  options.view.camera = cmd.camera;
  options.view.shadows = !cmd.no_shadows;
  options.view.reflections = !cmd.no_reflections;
  options.fps = cmd.fps;
  options.from_s = cmd.from_s;
  options.to_s = cmd.to_s;
  options.out = cmd.out;
  if (::isatty(STDERR_FILENO) && !cmd.frame_s) options.progress = ProgressBar();

  // the rows of a replay, read before any rendering
  std::vector<io::LogRow> rows;
  if (!cmd.replay.empty()) rows = io::ReadLogCsv(std::filesystem::path(cmd.replay) / "log.csv");

  if (cmd.frame_s) {
    render::CheckRenderOptions(options, model, ".png");
    if (cmd.replay.empty()) {
      render::CheckTimeInSpan("t_s", *cmd.frame_s, {0.0, spec.duration_s});
      rows = experiment::RunExperiment(spec, model);
    }
    render::RenderStill(options, *cmd.frame_s, rows, model, controller);
  } else if (cmd.replay.empty()) {
    render::RenderLiveVideo(options, spec, model);
  } else {
    render::RenderVideo(options, rows, model, controller);
  }
  std::cout << cmd.out << "\n";
  return 0;
}

}  // namespace

void RegisterRender(CLI::App& app, Runner& run) {
  auto cmd = std::make_shared<RenderCommand>();
  CLI::App* sub = app.add_subcommand(
      "render",
      "Render a run off-screen (OSMesa) to an H.264 MP4, or one frame to a PNG: live while "
      "the experiment runs, or replayed from a run's log");
  sub->add_option("experiment", cmd->experiment, "Experiment YAML (config/experiments/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  AddOutputOption(sub, "--out", cmd->out, "Output file: .mp4 for a video, .png with --frame")
      ->required();
  sub->add_option("--camera", cmd->camera, "A camera of the model: overview, top, transmission")
      ->capture_default_str();
  sub->add_option("--size", cmd->size, "Image size WIDTHxHEIGHT [px], even for videos")
      ->capture_default_str();
  sub->add_option("--fps", cmd->fps, "Video frame rate [frames/s]")
      ->capture_default_str()
      ->check(CLI::Range(1, render::kMaxFps));
  auto* from =
      sub->add_option("--from", cmd->from_s, "First frame's time [s] (default: the run's start)");
  auto* to = sub->add_option("--to", cmd->to_s, "End of the video [s] (default: the run's end)");
  sub->add_option("--frame", cmd->frame_s, "Render one still at this time [s] to --out (.png)")
      ->excludes(from)
      ->excludes(to);
  sub->add_option("--replay", cmd->replay,
                  "Render the rows of DIR/log.csv (a finished run) instead of running");
  AddSetOption(sub, cmd->set);
  sub->add_flag("--no-shadows", cmd->no_shadows, "Draw without shadows (faster)");
  sub->add_flag("--no-reflections", cmd->no_reflections, "Draw without floor reflections");
  sub->callback([cmd, &run] {
    run = NamingFlags({{"out", "--out"},
                       {"fps", "--fps"},
                       {"from_s", "--from"},
                       {"to_s", "--to"},
                       {"t_s", "--frame"}},
                      [cmd] { return RunRender(*cmd); });
  });
}

}  // namespace pneumarm::cli
