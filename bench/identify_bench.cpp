// Cost of identifying eq. 4 from a 60 s log (target: under 30 s): the output-error
// fit of `pneumarm identify` (input delays 0..5 periods tried) on the 60 s PRBS run
// of the ideal plant at 134 kg, the log simulated once before timing.

#include <benchmark/benchmark.h>

#include <string>

#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/identify/linear_fit.hpp"
#include "pneumarm/sim/linearization.hpp"

namespace {

pneumarm::identify::LogSignals SixtySecondLog() {
  namespace ex = pneumarm::experiment;
  ex::ExperimentSpec spec =
      ex::LoadExperiment(std::string(PNEUMARM_SOURCE_DIR) + "/config/experiments/excitation_prbs_134.yaml");
  spec.duration_s = 60.0;
  spec.pneumatics = pneumarm::sim::IdealisedParams(spec.pneumatics);
  ex::PrbsExcitation prbs;
  prbs.t_begin_s = 0.2;
  prbs.t_end_s = spec.duration_s;
  prbs.amplitude_v = 0.1;
  prbs.bit_period_s = 0.04;
  prbs.seed = 12;
  prbs.doublet = true;
  spec.valve_schedule = ex::PrbsSegments(prbs);
  spec.position_hold_gain_v_per_m = 0.25;
  const pneumarm::sim::ArmModel model = ex::BuildArmModel(spec);
  pneumarm::identify::LogSignals s;
  s.file = "excitation_prbs_134 (ideal plant, 60 s)";
  for (const pneumarm::io::LogRow& r : ex::RunExperiment(spec, model)) {
    s.t_s.push_back(r.t_s);
    s.u_v.push_back(r.u_v);
    s.y_m.push_back(r.y_m);
  }
  pneumarm::identify::CheckLogSignals(s, {});
  return s;
}

void BM_IdentifyLinear60s(benchmark::State& state) {
  static const pneumarm::identify::LogSignals log = SixtySecondLog();
  for (auto _ : state) {
    const pneumarm::identify::LinearFit fit = pneumarm::identify::FitLinearModel(log);
    benchmark::DoNotOptimize(fit.model.a1);
    state.counters["a1_per_s2"] = fit.model.a1;
    state.counters["iterations"] = fit.iterations;
  }
}
BENCHMARK(BM_IdentifyLinear60s)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
