// Off-screen rendering throughput (software OpenGL, llvmpipe): frames per second at
// 640x480 and 1280x720 with shadows and reflections on and off, and the cost of
// H.264 encoding on its own thread relative to rendering alone.

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "pneumarm/control/table2.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/render/row_renderer.hpp"
#include "pneumarm/render/video_encoder.hpp"

namespace {

using namespace pneumarm;

constexpr const char* kExperiment = PNEUMARM_SOURCE_DIR "/config/experiments/variable_ppva.yaml";
// frames of each timed clip: 2 s of video at 30 fps
constexpr int kClipFrames = 60;

// rows along the paper's Table 2, one per video frame from t = 8 s (the arm moving)
std::vector<io::LogRow> Table2Rows(int frames, int fps) {
  const control::Trajectory j1 = control::Table2Joint1();
  const control::Trajectory j3 = control::Table2Joint3();
  const control::Trajectory j4 = control::Table2Joint4();
  std::vector<io::LogRow> rows(frames);
  for (int k = 0; k < frames; ++k) {
    io::LogRow& r = rows[k];
    r.t_s = 8.0 + static_cast<double>(k) / fps;
    r.y_true_m = j1.Sample(r.t_s).position;
    r.q3_m = j3.Sample(r.t_s).position;
    r.q4_rad = j4.Sample(r.t_s).position;
  }
  return rows;
}

// the paper's experiment's model and a row renderer for one image size and setting
struct Bench {
  Bench(int width, int height, bool effects)
      : spec(experiment::LoadExperiment(kExperiment)), model(experiment::BuildArmModel(spec)) {
    render::RendererSettings view;
    view.width_px = width;
    view.height_px = height;
    view.shadows = effects;
    view.reflections = effects;
    renderer = std::make_unique<render::RowRenderer>(
        model.mj(), model.layout(), [this](double y_m) { return model.Joint1Angle(y_m); },
        model.file().string(), view, render::FrameTimes{0.0, 1.0, 30}, "PPVA",
        [](int, const render::Image&) {});
  }
  experiment::ExperimentSpec spec;
  sim::ArmModel model;
  std::unique_ptr<render::RowRenderer> renderer;
};

void BM_Render(benchmark::State& state) {
  Bench bench(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
              state.range(2) != 0);
  const auto rows = Table2Rows(kClipFrames, 30);
  std::size_t k = 0;
  // the process's CPU time, llvmpipe's rasteriser threads included: what a frame costs
  // whatever else the machine is running
  const std::clock_t cpu_start = std::clock();
  for (auto _ : state) {
    benchmark::DoNotOptimize(bench.renderer->RenderRow(rows[k++ % rows.size()]).rgb.data());
  }
  const double cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                             benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_frame"] = 1e3 * cpu_s / static_cast<double>(state.iterations());
  state.SetLabel(state.range(2) ? "shadows+reflections" : "plain");
}
BENCHMARK(BM_Render)
    ->ArgNames({"w", "h", "effects"})
    ->Args({640, 480, 1})
    ->Args({640, 480, 0})
    ->Args({1280, 720, 1})
    ->Args({1280, 720, 0})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0)
    ->UseRealTime();

// a clip rendered alone, then rendered and encoded (x264 on the encoder's thread):
// the counter "ratio" is the second's wall time over the first's
void BM_RenderEncodeRatio(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int height = static_cast<int>(state.range(1));
  Bench bench(width, height, true);
  const auto rows = Table2Rows(kClipFrames, 30);
  const std::filesystem::path out = std::filesystem::temp_directory_path() /
                                    ("pneumarm_render_bench_" + std::to_string(::getpid()) + ".mp4");
  double render_s = 0.0;
  double encode_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& row : rows) benchmark::DoNotOptimize(bench.renderer->RenderRow(row).rgb.data());
    const auto t1 = std::chrono::steady_clock::now();
    render::VideoSettings video;
    video.width_px = width;
    video.height_px = height;
    render::VideoEncoder encoder(out, video);
    for (const auto& row : rows) encoder.Push(bench.renderer->RenderRow(row));
    encoder.Finish();
    const auto t2 = std::chrono::steady_clock::now();
    render_s += std::chrono::duration<double>(t1 - t0).count();
    encode_s += std::chrono::duration<double>(t2 - t1).count();
  }
  std::filesystem::remove(out);
  state.counters["ratio"] = encode_s / render_s;
  state.counters["render_fps"] = kClipFrames * state.iterations() / render_s;
  state.counters["render_encode_fps"] = kClipFrames * state.iterations() / encode_s;
}
BENCHMARK(BM_RenderEncodeRatio)
    ->ArgNames({"w", "h"})
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Iterations(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

