// Cost of one control period of every registered law (target: under 1 us a call); the
// plugin row runs the example plugin (docs/examples/plugin, pva_ff's math through the
// plugin ABI), so BM_ControllerStep/plugin is the ABI's cost beside BM_ControllerStep/pva_ff.

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>

#include "pneumarm/control/control_cycle.hpp"
#include "pneumarm/control/controller_registry.hpp"
#include "pneumarm/control/table2.hpp"

namespace {

using pneumarm::control::ControllerEntry;
using pneumarm::control::ControllerInput;
using pneumarm::control::ControllerKind;
using pneumarm::control::TrajectoryPoint;

// one Step() per iteration along Table 2's first-joint reference, with a varying mass
void BM_ControllerStep(benchmark::State& state, ControllerKind kind) {
  pneumarm::control::CycleSpec spec;
  spec.controller = kind;
#ifdef PNEUMARM_EXAMPLE_PLUGIN
  spec.plugin.library = PNEUMARM_EXAMPLE_PLUGIN;
#endif
  spec.pva.differentiator.velocity_filter = {pneumarm::control::LowPassOrder::kButterworth2,
                                             30.0};
  spec.pva.differentiator.acceleration_filter = {
      pneumarm::control::LowPassOrder::kButterworth2, 20.0};
  std::unique_ptr<pneumarm::control::Controller> controller =
      pneumarm::control::MakeController(spec);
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
    benchmark::DoNotOptimize(controller->Step(inputs[k]));
    k = (k + 1) % kSamples;
  }
}

// one benchmark per row of the registry's table (the open loop has no controller)
const bool kRegistered = [] {
  for (const ControllerEntry& entry : pneumarm::control::ControllerTable()) {
    if (!entry.make) continue;
#ifndef PNEUMARM_EXAMPLE_PLUGIN
    if (entry.kind == ControllerKind::kPlugin) continue;  // built without the tests' plugin
#endif
    benchmark::RegisterBenchmark((std::string("BM_ControllerStep/") + entry.name).c_str(),
                                 BM_ControllerStep, entry.kind);
  }
  return true;
}();

}  // namespace
