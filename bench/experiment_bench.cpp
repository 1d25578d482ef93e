// One 60 s experiment end to end (the paper's variable-mass PPVA run), on one core:
// the target is at least 50x real time, i.e. under 1.2 s a run.

#include <benchmark/benchmark.h>

#include <string>

#include "pneumarm/experiment/runner.hpp"

namespace {

void BM_Experiment(benchmark::State& state, const char* file) {
  const pneumarm::experiment::ExperimentSpec spec = pneumarm::experiment::LoadExperiment(
      std::string(PNEUMARM_SOURCE_DIR) + "/config/experiments/" + file);
  const pneumarm::sim::ArmModel model = pneumarm::experiment::BuildArmModel(spec);
  for (auto _ : state) {
    benchmark::DoNotOptimize(pneumarm::experiment::RunExperiment(spec, model));
  }
  state.counters["real_time_factor"] = benchmark::Counter(
      spec.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_Experiment, variable_ppva_60s, "variable_ppva.yaml")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Experiment, mass_134_spva_60s, "mass_134_spva.yaml")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
