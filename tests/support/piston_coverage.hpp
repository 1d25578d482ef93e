#pragma once
// The coverage study of the piston fit's 95 % intervals, shared by its small version in
// the suite (tests/identify/piston_coverage_test.cpp) and the full one
// (bench/identify_bench.cpp, BM_PistonCoverage): rigs drawn from a seeded prior of the
// model class (the project's simulator, config/robot.yaml's plant with flow scale
// 0.7-1.4, dead zones 3-7 % per side, F_c 15-35 N, F_s - F_c 5-25 N, C_f 180-400 N s/m,
// loop delay 2-12 ms, uniform), each run as the PRBS excitation at 134 kg (seed: the
// rig's number + 1) and fitted from robot.yaml's values with no delay; a tally of the
// intervals that hold the truth. Header only: bench/ includes it as well as tests/.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "excitation_log.hpp"
#include "pneumarm/identify/piston_fit.hpp"

namespace pneumarm::testing {

// the unknowns and the loop delay
inline constexpr int kCoverageShown = identify::kPistonUnknowns + 1;

struct CoverageRig {
  int index = 0;                          // its number in the prior's stream
  experiment::ExperimentSpec spec;        // the run that makes its log
  std::array<double, kCoverageShown> truth{};  // in the order of PistonUnknowns, then the delay [s]
};

// rigs first..first+count-1 of the prior, `duration_s` long each, under the shipped
// excitation `experiment_file` (the 40 ms PRBS by default): rig r's draws are the same
// whatever is run (the stream is drawn from rig 0 on)
inline std::vector<CoverageRig> CoverageRigs(int first, int count, double duration_s,
                                             const std::string& experiment_file =
                                                 PrbsExperimentFile()) {
  std::mt19937_64 rng(20261223);
  const auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  std::vector<CoverageRig> out;
  for (int r = 0; r < first + count; ++r) {
    CoverageRig rig;
    rig.index = r;
    rig.spec = experiment::LoadExperiment(experiment_file);
    rig.spec.duration_s = duration_s;
    rig.spec.seed = static_cast<std::uint64_t>(r + 1);
    pneumatics::ActuatorParams& p = rig.spec.pneumatics;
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
    rig.truth = {scale,
                 p.valve.dead_zone_fraction,
                 p.valve.dead_zone_negative_fraction,
                 p.friction.coulomb_n,
                 p.friction.static_n - p.friction.coulomb_n,
                 p.friction.viscous_n_s_per_m,
                 p.loop_delay_s};
    if (r >= first) out.push_back(rig);
  }
  return out;
}

// the intervals that hold the truth, per unknown (and the delay); an estimate on a bound
// is not counted (its interval is not meaningful)
struct CoverageTally {
  std::array<int, kCoverageShown> covered{};
  std::array<int, kCoverageShown> counted{};
  // those held by the cluster-robust sandwich alone (the intervals before the mismatch
  // part)
  std::array<int, kCoverageShown> covered_robust{};
  // those held without the multiple-minima part (robust and mismatch in quadrature)
  std::array<int, kCoverageShown> covered_without_minima{};
  // those held without the held-constants part (robust, mismatch and minima)
  std::array<int, kCoverageShown> covered_without_held{};

  // adds one rig's fit; prints each estimate, its interval and the truth
  void Add(const CoverageRig& rig, const identify::PistonFit& fit) {
    for (int i = 0; i < kCoverageShown; ++i) {
      const bool delay = i == identify::kPistonUnknowns;
      const double v = delay ? fit.delay_s : fit.values[i];
      // the interval's parts (identify::IntervalParts), the delay's after the unknowns
      const identify::IntervalParts& parts = fit.interval[delay ? fit.unknowns.size() : i];
      const double half = fit.t_quantile * parts.total;
      if (delay ? fit.delay_at_bound : fit.at_bound[i]) continue;
      const double error = v - rig.truth[i];
      const bool holds = std::abs(error) <= half;
      const bool held_robust = std::abs(error) <= fit.t_quantile * parts.sandwich;
      const bool held_without_minima =
          std::abs(error) <= fit.t_quantile * std::hypot(parts.robust, parts.mismatch);
      const bool held_without_held =
          std::abs(error) <= fit.t_quantile * std::sqrt(std::max(
                                  parts.total * parts.total - parts.held * parts.held, 0.0));
      ++counted[i];
      covered_without_held[i] += held_without_held;
      covered[i] += holds;
      covered_robust[i] += held_robust;
      covered_without_minima[i] += held_without_minima;
      std::printf("rig %d %-28s truth %.5g fit %.5g +- %.3g (%+.2f %%)%s\n", rig.index,
                  delay ? "loop_delay_s" : fit.unknowns[i].name.c_str(), rig.truth[i], v, half,
                  100.0 * (v / rig.truth[i] - 1.0), holds ? "" : "  MISS");
      // the error and each part (standard errors, the estimate's unit)
      std::printf(
          "rig %d %-28s parts: error %.3g sandwich %.3g jackknife %.3g mismatch %.3g minima %.3g "
          "held %.3g",
          rig.index, delay ? "loop_delay_s" : fit.unknowns[i].name.c_str(), error, parts.sandwich,
          parts.jackknife, parts.mismatch, parts.minima, parts.held);
      for (const identify::IntervalParts::Split& sp : parts.splits) {
        std::printf(" %s %.3g (%.3g +- %.3g)", sp.name.c_str(), sp.mismatch, sp.contrast,
                    sp.contrast_noise);
      }
      for (const identify::IntervalParts::Held& h : parts.held_by_constant) {
        std::printf(" %s %.3g", h.key.c_str(), h.std_error);
      }
      std::printf("\n");
    }
    std::printf("rig %d cost / noise floor %.3g (first fit %.3g), restarts %d, kept %d, minima "
                "within the noise %d (tolerance %.3g), Gauss-Newton steps %d (the step at the "
                "end %.2g standard errors)\n",
                rig.index, fit.cost_ratio, fit.cost_ratio_first, fit.restarts, fit.restart_kept,
                fit.minima_within, fit.minima_tolerance, fit.continuations,
                fit.final_step_length);
    // each minimum the first stage ended in: its cost over the noise floor, its cost
    // above the least's over the noise floor's per-residual variance (2 floor / N), its
    // estimates' errors
    double least = 0.0;
    for (std::size_t k = 0; k < fit.minima.size(); ++k) {
      if (k == 0 || fit.minima[k].cost < least) least = fit.minima[k].cost;
    }
    const double per_residual =
        fit.residuals > 0 ? 2.0 * fit.noise_floor_cost / static_cast<double>(fit.residuals) : 0.0;
    for (std::size_t k = 0; k < fit.minima.size(); ++k) {
      const identify::PistonFit::Minimum& m = fit.minima[k];
      std::printf("rig %d minimum %zu: cost / floor %.4g, (cost - least) / (2 floor / N) %.4g, errors [%%]",
                  rig.index, k, m.cost / fit.noise_floor_cost,
                  per_residual > 0.0 ? (m.cost - least) / per_residual : 0.0);
      for (int i = 0; i < kCoverageShown; ++i) {
        const bool delay = i == identify::kPistonUnknowns;
        const double v = delay ? m.delay_s : m.values[i];
        std::printf(" %+.3g", 100.0 * (v / rig.truth[i] - 1.0));
      }
      std::printf("\n");
    }
  }
  int Covered() const {
    int n = 0;
    for (int c : covered) n += c;
    return n;
  }
  int Counted() const {
    int n = 0;
    for (int c : counted) n += c;
    return n;
  }
  int CoveredRobust() const {
    int n = 0;
    for (int c : covered_robust) n += c;
    return n;
  }
  int CoveredWithoutHeld() const {
    int n = 0;
    for (int c : covered_without_held) n += c;
    return n;
  }
  int CoveredWithoutMinima() const {
    int n = 0;
    for (int c : covered_without_minima) n += c;
    return n;
  }
  double Share() const { return Counted() > 0 ? static_cast<double>(Covered()) / Counted() : 0.0; }
};

}  // namespace pneumarm::testing
