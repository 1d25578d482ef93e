// Cost of identifying eq. 4 from a 60 s log (target: under 30 s): the output-error
// fit of `pneumarm identify` (input delays 0..5 periods tried) on the 60 s PRBS run
// of the ideal plant at 134 kg, the log simulated once before timing.

#include <benchmark/benchmark.h>

#include <string>

#include "../tests/support/excitation_log.hpp"
#include "pneumarm/identify/linear_fit.hpp"
#include "pneumarm/identify/piston_fit.hpp"
#include "pneumarm/sim/linearization.hpp"

namespace {

pneumarm::identify::LogSignals SixtySecondLog() {
  pneumarm::experiment::ExperimentSpec spec = pneumarm::testing::PrbsExcitation(60.0);
  spec.pneumatics = pneumarm::sim::IdealisedParams(spec.pneumatics);
  pneumarm::testing::UseSmallPrbs(&spec);
  return pneumarm::testing::RunLog(spec, "excitation_prbs_134 (ideal plant, 60 s)");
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

namespace {

// the 60 s PRBS run of the configured plant (config/robot.yaml with the rig profile's
// 5.56 ms loop delay) for the piston model, simulated once before timing
pneumarm::identify::LogSignals SixtySecondConfiguredLog() {
  pneumarm::experiment::ExperimentSpec spec = pneumarm::testing::PrbsExcitation(60.0);
  spec.pneumatics.loop_delay_s = 5.56e-3;
  return pneumarm::testing::RunLog(spec, "excitation_prbs_134 (configured plant, 60 s)");
}

// the piston model's fit of `pneumarm identify --model piston` from a start away from
// the plant (conductances x0.7, dead zones 3.5 %, F_c 15 N, F_s 20 N, C_f x1.5, no
// delay); pneumatic sub-steps of the fit: state.range(0) (0, the default: the
// profile's 4)
void BM_IdentifyPiston60s(benchmark::State& state) {
  static const pneumarm::identify::LogSignals log = SixtySecondConfiguredLog();
  pneumarm::pneumatics::ActuatorParams start = pneumarm::testing::PrbsExcitation(1.0).pneumatics;
  start.valve.sonic_conductance_m3_per_s_pa *= 0.7;
  start.valve.leak_conductance_supply_m3_per_s_pa *= 0.7;
  start.valve.leak_conductance_exhaust_m3_per_s_pa *= 0.7;
  start.valve.dead_zone_fraction = 0.035;
  start.valve.dead_zone_negative_fraction = 0.035;
  start.friction.coulomb_n = 15.0;
  start.friction.static_n = 20.0;
  start.friction.viscous_n_s_per_m *= 1.5;
  pneumarm::identify::PistonFitOptions options;
  options.substeps = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const pneumarm::identify::PistonFit fit = pneumarm::identify::FitPistonModel(
        log, start, pneumarm::identify::LogMass_kg(log), options);
    benchmark::DoNotOptimize(fit.values[1]);
    state.counters["dead_zone_positive"] = fit.values[1];
    state.counters["delay_ms"] = fit.delay_s * 1e3;
    state.counters["iterations"] = fit.iterations;
  }
}
// CPU: of the whole process, the Ceres threads' included
BENCHMARK(BM_IdentifyPiston60s)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime();

}  // namespace
