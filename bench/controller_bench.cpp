// Cost of one control period of the SPVA and the PPVA (target: under 1 us a call).

#include <benchmark/benchmark.h>

#include <cmath>

#include "pneumarm/control/pva_controller.hpp"
#include "pneumarm/control/table2.hpp"

namespace {

using pneumarm::control::ControllerInput;
using pneumarm::control::PvaConfig;
using pneumarm::control::PvaController;
using pneumarm::control::PvaMode;
using pneumarm::control::TrajectoryPoint;

// one Step() per iteration along Table 2's first-joint reference, with a varying mass
void BM_ControllerStep(benchmark::State& state, PvaMode mode) {
  PvaConfig config;
  config.mode = mode;
  config.differentiator.velocity_filter = {pneumarm::control::LowPassOrder::kButterworth2, 30.0};
  config.differentiator.acceleration_filter = {pneumarm::control::LowPassOrder::kButterworth2,
                                               20.0};
  PvaController controller(config);
  const pneumarm::control::Trajectory reference = pneumarm::control::Table2Joint1();
  constexpr double kPeriod_s = 1.8e-3;
  constexpr int kSamples = 4096;
  // precomputed inputs, so that only the controller is timed
  static ControllerInput inputs[kSamples];
  for (int k = 0; k < kSamples; ++k) {
    const double t = 9.0 + k * kPeriod_s;
    const TrajectoryPoint r = reference.Sample(t);
    inputs[k] = {t, r.position - 5e-4 * std::sin(t), r.position, r.velocity, r.acceleration,
                 134.0 + 40.0 * std::sin(0.5 * t)};
  }
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(controller.Step(inputs[k]));
    k = (k + 1) % kSamples;
  }
}

BENCHMARK_CAPTURE(BM_ControllerStep, spva, PvaMode::kFixed);
BENCHMARK_CAPTURE(BM_ControllerStep, ppva, PvaMode::kScheduled);

}  // namespace
