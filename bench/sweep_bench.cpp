// The smoke sweep's 8 cases of 3 s: run directly (specs and models built beforehand,
// RunExperiment + ComputeMetrics only) against the sweep runner on 1 and 2 threads.
// The overhead of a case is the difference of the per-case times; the parallel
// efficiency is cases_per_s on 2 threads over cases_per_s on 1.

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "pneumarm/experiment/metrics.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/sweep/sweep_runner.hpp"
#include "pneumarm/sweep/sweep_spec.hpp"

namespace {

const std::string kSmoke = std::string(PNEUMARM_SOURCE_DIR) + "/config/sweeps/smoke.yaml";

void BM_SmokeDirect(benchmark::State& state) {
  const pneumarm::sweep::SweepSpec sweep = pneumarm::sweep::LoadSweep(kSmoke);
  std::vector<pneumarm::experiment::ExperimentSpec> specs;
  std::vector<std::unique_ptr<pneumarm::sim::ArmModel>> models;
  for (std::size_t i = 0; i < sweep.cases.size(); ++i) {
    specs.push_back(pneumarm::sweep::BuildCase(sweep, i).spec);
    models.push_back(
        std::make_unique<pneumarm::sim::ArmModel>(pneumarm::experiment::BuildArmModel(specs[i])));
  }
  for (auto _ : state) {
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const auto rows = pneumarm::experiment::RunExperiment(specs[i], *models[i]);
      benchmark::DoNotOptimize(pneumarm::experiment::ComputeMetrics(rows, specs[i].joint1));
    }
  }
  state.counters["cases_per_s"] = benchmark::Counter(
      static_cast<double>(specs.size() * state.iterations()), benchmark::Counter::kIsRate);
}

void BM_SmokeSweep(benchmark::State& state) {
  const pneumarm::sweep::SweepSpec sweep = pneumarm::sweep::LoadSweep(kSmoke);
  std::vector<std::size_t> all(sweep.cases.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        pneumarm::sweep::RunCases(sweep, all, static_cast<int>(state.range(0))));
  }
  state.counters["cases_per_s"] = benchmark::Counter(
      static_cast<double>(all.size() * state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_SmokeDirect)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_SmokeSweep)
    ->ArgName("jobs")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

}  // namespace
