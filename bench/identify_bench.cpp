// Cost of identifying eq. 4 from a 60 s log (target: under 30 s): the output-error
// fit of `pneumarm identify` (input delays 0..5 periods tried) on the 60 s PRBS run
// of the ideal plant at 134 kg, the log simulated once before timing.

#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "../tests/support/excitation_log.hpp"
#include "../tests/support/piston_coverage.hpp"
#include "pneumarm/identify/friction_shape.hpp"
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

// the PRBS run of the configured plant (config/robot.yaml with the rig profile's
// 5.56 ms loop delay) for the piston model, `duration_s` long, simulated once before
// timing
pneumarm::identify::LogSignals ConfiguredLog(double duration_s) {
  pneumarm::experiment::ExperimentSpec spec = pneumarm::testing::PrbsExcitation(duration_s);
  spec.pneumatics.loop_delay_s = 5.56e-3;
  return pneumarm::testing::RunLog(spec, "excitation_prbs_134 (configured plant)");
}

// the piston model's fit of `pneumarm identify --model piston` from a start away from
// the plant (conductances x0.7, dead zones 3.5 %, F_c 15 N, F_s 20 N, C_f x1.5, no
// delay) on a log of state.range(0) s (target at 60 s: at most 10 s of CPU). Memory:
// peak_rss_mb is the process's peak resident set (the log's simulation included); run
// each length in a process of its own (--benchmark_filter=BM_IdentifyPiston/60, /120)
// to compare them (target: 120 s at most twice 60 s)
void BM_IdentifyPiston(benchmark::State& state) {
  const pneumarm::identify::LogSignals log = ConfiguredLog(static_cast<double>(state.range(0)));
  pneumarm::pneumatics::ActuatorParams start = pneumarm::testing::PrbsExcitation(1.0).pneumatics;
  start.valve.sonic_conductance_m3_per_s_pa *= 0.7;
  start.valve.leak_conductance_supply_m3_per_s_pa *= 0.7;
  start.valve.leak_conductance_exhaust_m3_per_s_pa *= 0.7;
  start.valve.dead_zone_fraction = 0.035;
  start.valve.dead_zone_negative_fraction = 0.035;
  start.friction.coulomb_n = 15.0;
  start.friction.static_n = 20.0;
  start.friction.viscous_n_s_per_m *= 1.5;
  const pneumarm::identify::PistonFitOptions options;
  for (auto _ : state) {
    const pneumarm::identify::PistonFit fit = pneumarm::identify::FitPistonModel(
        log, start, pneumarm::identify::LogMass_kg(log), options);
    benchmark::DoNotOptimize(fit.values[1]);
    state.counters["dead_zone_positive"] = fit.values[1];
    state.counters["delay_ms"] = fit.delay_s * 1e3;
    state.counters["iterations"] = fit.iterations;
    state.counters["restarts"] = fit.restarts;
    state.counters["delays_tried"] = fit.delays_tried;
    state.counters["cost_ratio_first"] = fit.cost_ratio_first;
    state.counters["cost_ratio"] = fit.cost_ratio;
    for (int i = 0; i < pneumarm::identify::kPistonUnknowns; ++i) {
      state.counters[fit.unknowns[i].name] = fit.values[i];
      state.counters[fit.unknowns[i].name + "_se"] = fit.std_error[i];
    }
    state.counters["delay_se_ms"] = fit.delay_std_error_s * 1e3;
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
}
// CPU: of the whole process, the Ceres threads' included
BENCHMARK(BM_IdentifyPiston)
    ->Arg(60)
    ->Arg(120)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime();

// what `identify --model piston` adds to the fit above: the friction's shape against the
// log (identify/friction_shape) on the same log of state.range(0) s
void BM_FrictionShape(benchmark::State& state) {
  const pneumarm::identify::LogSignals log = ConfiguredLog(static_cast<double>(state.range(0)));
  const double area_m2 = pneumarm::testing::PrbsExcitation(1.0).pneumatics.cylinder.area_m2;
  for (auto _ : state) {
    const pneumarm::identify::FrictionShapeProfile p = pneumarm::identify::ProfileFrictionShape(
        log, pneumarm::identify::LogMass_kg(log), area_m2);
    benchmark::DoNotOptimize(p.viscous_low_n_s_per_m);
    state.counters["rows"] = static_cast<double>(p.rows);
    state.counters["viscous_pinned"] = p.viscous_pinned ? 1.0 : 0.0;
  }
}
BENCHMARK(BM_FrictionShape)->Arg(60)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

namespace {

// The coverage study of the piston fit's 95 % intervals (tests/support/piston_coverage):
// state.range(0) rigs of the prior from rig state.range(1) on (BM_PistonCoverage/40/0 is
// the study; BM_PistonCoverage/COUNT/FIRST runs a part of it, each rig with the draws it
// has in the whole), each the 20 s PRBS excitation at 134 kg fitted from robot.yaml's
// values with no delay; the counters are the share of intervals that contain the truth,
// per unknown and over all (target: 0.9), and covered / counted. Not a timing figure:
// one iteration
void PistonCoverage(benchmark::State& state, const std::string& experiment_file,
                    const pneumarm::identify::PistonFitOptions& options = {}) {
  const pneumarm::pneumatics::ActuatorParams nominal =
      pneumarm::testing::PrbsExcitation(1.0).pneumatics;
  pneumarm::testing::CoverageTally tally;
  for (auto _ : state) {
    for (const pneumarm::testing::CoverageRig& rig : pneumarm::testing::CoverageRigs(
             static_cast<int>(state.range(1)), static_cast<int>(state.range(0)), 20.0,
             experiment_file)) {
      const pneumarm::identify::LogSignals log =
          pneumarm::testing::RunLog(rig.spec, "coverage rig " + std::to_string(rig.index));
      tally.Add(rig, pneumarm::identify::FitPistonModel(
                         log, nominal, pneumarm::identify::LogMass_kg(log), options));
      std::fflush(stdout);
    }
  }
  for (int i = 0; i < pneumarm::testing::kCoverageShown; ++i) {
    const std::string name = i == pneumarm::identify::kPistonUnknowns
                                 ? "loop_delay_s"
                                 : pneumarm::identify::PistonUnknowns(nominal)[i].name;
    state.counters[name] = tally.counted[i] > 0
                               ? static_cast<double>(tally.covered[i]) / tally.counted[i]
                               : 0.0;
  }
  state.counters["all"] = tally.Share();
  state.counters["covered_robust"] = tally.CoveredRobust();
  state.counters["covered_without_minima"] = tally.CoveredWithoutMinima();
  state.counters["covered_without_held"] = tally.CoveredWithoutHeld();
  state.counters["covered"] = tally.Covered();
  state.counters["counted"] = tally.Counted();
}
void BM_PistonCoverage(benchmark::State& state) {
  PistonCoverage(state, pneumarm::testing::PrbsExperimentFile());
}
// the same rigs under the friction's excitation (excitation_friction_134.yaml, 100 ms
// bits): what the intervals do on the log that pins C_f, with the friction the chain's
// (--friction-from chain, the baseline BM_PistonCoverageForceBalance is set beside; the
// default source would make the two the same)
void BM_PistonCoverageFriction(benchmark::State& state) {
  pneumarm::identify::PistonFitOptions options;
  options.friction_from = pneumarm::identify::PistonFitOptions::FrictionSource::kChain;
  PistonCoverage(state, pneumarm::testing::FrictionExperimentFile(), options);
}
BENCHMARK(BM_PistonCoverageFriction)
    ->Args({40, 0})
    ->ArgsProduct({{4}, benchmark::CreateDenseRange(0, 36, 4)})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
// the same with the friction from the force balance (--friction-from force-balance, the
// default) where it pins C_f
void BM_PistonCoverageForceBalance(benchmark::State& state) {
  pneumarm::identify::PistonFitOptions options;
  options.friction_from = pneumarm::identify::PistonFitOptions::FrictionSource::kForceBalance;
  PistonCoverage(state, pneumarm::testing::FrictionExperimentFile(), options);
}
BENCHMARK(BM_PistonCoverageForceBalance)
    ->Args({40, 0})
    ->ArgsProduct({{4}, benchmark::CreateDenseRange(0, 36, 4)})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK(BM_PistonCoverage)
    ->Args({12, 0})
    ->Args({40, 0})
    ->ArgsProduct({{1, 2, 4}, benchmark::CreateDenseRange(0, 39, 1)})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace
