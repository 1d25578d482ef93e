// One evaluation of the calibration objective: the two 134 kg runs of 60 s at each of
// the first N noise seeds (the argument: 1, and pneumarm calibrate's default 3), the runs
// on the cores, with the rig unknowns at their starts. A calibration of five unknowns
// must finish in under 15 minutes.

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/identify/calibration.hpp"

namespace {

void BM_CalibrationObjective(benchmark::State& state) {
  namespace ex = pneumarm::experiment;
  const std::string dir = std::string(PNEUMARM_SOURCE_DIR) + "/config/experiments/";
  const std::vector<ex::ExperimentSpec> specs = {ex::LoadExperiment(dir + "mass_134_ppva.yaml"),
                                                 ex::LoadExperiment(dir + "mass_134_spva.yaml")};
  const ex::PaperTable3 paper =
      ex::LoadPaperTable3(std::string(PNEUMARM_SOURCE_DIR) + "/" + ex::kPaperTable3RelativePath);
  const auto unknowns = pneumarm::identify::RigUnknowns();
  std::vector<double> start;
  for (const auto& u : unknowns) start.push_back(u.start);
  const auto seeds = pneumarm::identify::NoiseSeeds(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(pneumarm::identify::Evaluate(specs, unknowns, start, paper, seeds));
  }
}

BENCHMARK(BM_CalibrationObjective)
    ->Arg(1)
    ->Arg(3)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace
