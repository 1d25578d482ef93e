// One evaluation of the calibration objective: the two 134 kg runs of 60 s, each on
// its own thread, with the rig unknowns at their starts. A calibration of five
// unknowns with 50 evaluations must finish in under 15 minutes (18 s an evaluation).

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
  for (auto _ : state) {
    benchmark::DoNotOptimize(pneumarm::identify::Evaluate(specs, unknowns, start, paper));
  }
}

BENCHMARK(BM_CalibrationObjective)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(3);

}  // namespace
