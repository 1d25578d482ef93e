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

}  // namespace

namespace {

// The coverage study of the piston fit's 95 % intervals: state.range(0) rigs drawn from a
// seeded prior of the model class (the project's simulator, config/robot.yaml's plant
// with flow scale 0.7-1.4, dead zones 3-7 % per side, F_c 15-35 N, F_s - F_c 5-25 N, C_f
// 180-400 N s/m, loop delay 2-12 ms, uniform), each run as the 20 s PRBS excitation at
// 134 kg and fitted from robot.yaml's values with no delay; the counters are the share of
// intervals that contain the truth, per unknown and over all (target: 0.9). Not a timing
// figure: one iteration, run with --benchmark_filter=BM_PistonCoverage
void BM_PistonCoverage(benchmark::State& state) {
  const int rigs = static_cast<int>(state.range(0));
  const pneumarm::pneumatics::ActuatorParams nominal =
      pneumarm::testing::PrbsExcitation(1.0).pneumatics;
  std::mt19937_64 rng(20261223);
  const auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  constexpr int kShown = pneumarm::identify::kPistonUnknowns + 1;  // and the delay
  std::array<int, kShown> covered{}, counted{};
  for (auto _ : state) {
    for (int r = 0; r < rigs; ++r) {
      pneumarm::experiment::ExperimentSpec spec = pneumarm::testing::PrbsExcitation(20.0);
      spec.seed = static_cast<std::uint64_t>(r + 1);
      pneumarm::pneumatics::ActuatorParams& p = spec.pneumatics;
      const double scale = uniform(0.7, 1.4);
      p.valve.sonic_conductance_m3_per_s_pa *= scale;
      p.valve.leak_conductance_supply_m3_per_s_pa *= scale;
      p.valve.leak_conductance_exhaust_m3_per_s_pa *= scale;
      p.valve.flow_gain_kg_per_s_v *= scale;
      p.valve.dead_zone_fraction = uniform(0.03, 0.07);
      p.valve.dead_zone_negative_fraction = uniform(0.03, 0.07);
      p.friction.coulomb_n = uniform(15.0, 35.0);
      p.friction.static_n = p.friction.coulomb_n + uniform(5.0, 25.0);
      p.friction.viscous_n_s_per_m = uniform(180.0, 400.0);
      p.loop_delay_s = uniform(2e-3, 12e-3);
      const pneumarm::identify::LogSignals log =
          pneumarm::testing::RunLog(spec, "coverage rig " + std::to_string(r));
      const pneumarm::identify::PistonFit fit =
          pneumarm::identify::FitPistonModel(log, nominal, pneumarm::identify::LogMass_kg(log));
      const std::array<double, kShown> truth = {
          scale, p.valve.dead_zone_fraction, p.valve.dead_zone_negative_fraction,
          p.friction.coulomb_n, p.friction.static_n - p.friction.coulomb_n,
          p.friction.viscous_n_s_per_m, p.loop_delay_s};
      for (int i = 0; i < kShown; ++i) {
        const bool last = i == pneumarm::identify::kPistonUnknowns;
        const double v = last ? fit.delay_s : fit.values[i];
        const double se = last ? fit.delay_std_error_s : fit.std_error[i];
        const bool bound = last ? fit.delay_at_bound : fit.at_bound[i];
        if (bound) continue;
        ++counted[i];
        covered[i] += std::abs(v - truth[i]) <= fit.t_quantile * se;
        std::printf("rig %d %-28s truth %.5g fit %.5g +- %.3g%s\n", r,
                    last ? "loop_delay_s" : fit.unknowns[i].name.c_str(), truth[i], v,
                    fit.t_quantile * se, std::abs(v - truth[i]) <= fit.t_quantile * se ? "" : "  MISS");
      }
    }
  }
  int all = 0, all_counted = 0;
  for (int i = 0; i < kShown; ++i) {
    const std::string name = i == pneumarm::identify::kPistonUnknowns
                                 ? "loop_delay_s"
                                 : pneumarm::identify::PistonUnknowns(nominal)[i].name;
    state.counters[name] = counted[i] > 0 ? static_cast<double>(covered[i]) / counted[i] : 0.0;
    all += covered[i];
    all_counted += counted[i];
  }
  state.counters["all"] = all_counted > 0 ? static_cast<double>(all) / all_counted : 0.0;
}
BENCHMARK(BM_PistonCoverage)->Arg(12)->Arg(40)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
