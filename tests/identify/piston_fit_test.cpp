// The nonlinear fit of the piston model on logs made by the real simulator (MuJoCo, the
// pneumatic actuator, the sensors' noise and quantisation): the configured plant of
// config/robot.yaml with a loop delay and an uneven dead zone gives its dead zones,
// friction and delay back from a start away from them.

#include "pneumarm/identify/piston_fit.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "../support/excitation_log.hpp"
#include "../support/piston_coverage.hpp"
#include "pneumarm/identify/fit_uncertainty.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/io/hw/run_log.hpp"
#include "pneumarm/sim/linearization.hpp"

namespace pneumarm::identify {
namespace {

using pneumarm::testing::PrbsExcitation;
using pneumarm::testing::RunLog;

// the PRBS excitation of config/experiments on `plant`, `duration_s` long
LogSignals PrbsLog(const pneumatics::ActuatorParams& plant, double duration_s) {
  experiment::ExperimentSpec spec = PrbsExcitation(duration_s);
  spec.pneumatics = plant;
  return RunLog(spec, "excitation_prbs_134");
}

// the shipped profile with what the test's log is made with: a loop delay of 5.56 ms
// (the rig profile's fit before its CRS2 refit), the dead zone 5 % toward P->A and 6 %
// toward P->B
pneumatics::ActuatorParams ConfiguredPlant() {
  pneumatics::ActuatorParams p = PrbsExcitation(1.0).pneumatics;
  p.loop_delay_s = 5.56e-3;
  p.valve.dead_zone_negative_fraction = 0.06;
  return p;
}

// a start away from the truth: what a user would guess before the fit
pneumatics::ActuatorParams PerturbedStart(const pneumatics::ActuatorParams& truth) {
  pneumatics::ActuatorParams p = truth;
  p.loop_delay_s = 0.0;
  p.valve.dead_zone_fraction = 0.035;
  p.valve.dead_zone_negative_fraction = 0.035;
  p.valve.sonic_conductance_m3_per_s_pa *= 0.7;
  p.valve.leak_conductance_supply_m3_per_s_pa *= 0.7;
  p.valve.leak_conductance_exhaust_m3_per_s_pa *= 0.7;
  p.friction.coulomb_n = 15.0;
  p.friction.static_n = 20.0;
  p.friction.viscous_n_s_per_m *= 1.5;
  return p;
}

TEST(PistonFit, ConfiguredPlantGivesDeadZoneFrictionAndDelayBack) {
  const pneumatics::ActuatorParams truth = ConfiguredPlant();
  const LogSignals log = PrbsLog(truth, 20.0);
  const auto start = std::chrono::steady_clock::now();
  const PistonFit fit = FitPistonModel(log, PerturbedStart(truth), LogMass_kg(log));
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (int i = 0; i < kPistonUnknowns; ++i) {
    std::printf("%s = %.5g +- %.2g %s (start %.4g)%s\n", fit.unknowns[i].name.c_str(),
                fit.values[i], 1.96 * fit.std_error[i], fit.unknowns[i].unit.c_str(),
                fit.unknowns[i].start, fit.at_bound[i] ? " at bound" : "");
  }
  std::printf(
      "F_s = %.4g +- %.2g N, delay %d steps = %.4g ms, NRMSE y fit %.4f val %.4f, p val "
      "%.4f, %d iterations, %d delays profiled, %.1f s wall\n",
      fit.static_n, 1.96 * fit.static_std_error_n, fit.delay_steps, fit.delay_s * 1e3,
      fit.nrmse_y_fit, fit.nrmse_y_validation, fit.nrmse_p_validation, fit.iterations,
      fit.delays_tried, wall_s);
  EXPECT_NEAR(fit.values[1] / truth.valve.dead_zone_fraction, 1.0, 0.10);
  EXPECT_NEAR(fit.values[2] / truth.valve.dead_zone_negative_fraction, 1.0, 0.10);
  EXPECT_NEAR(fit.values[3] / truth.friction.coulomb_n, 1.0, 0.20);
  EXPECT_NEAR(fit.static_n / truth.friction.static_n, 1.0, 0.20);
  EXPECT_NEAR(fit.delay_s, truth.loop_delay_s, 1.8e-3);
  // the flow gain: the start had 0.7 of the truth's conductance
  EXPECT_NEAR(fit.values[0] * 0.7, 1.0, 0.05);
  // the held-out part, each segment simulated from its measured start
  EXPECT_LT(fit.nrmse_y_validation, 0.1);
  EXPECT_LT(fit.nrmse_p_validation, 0.1);
  // the intervals are finite and cover what they say they do at this residual level
  for (int i = 0; i < kPistonUnknowns; ++i) EXPECT_GT(fit.std_error[i], 0.0) << i;
  EXPECT_TRUE(fit.converged);
  // the configured plant's valve has equal edges: the log does not support the exhaust
  // ratio (the one optional unknown tried by default), and the fit keeps the six
  ASSERT_EQ(fit.optional.size(), 1u);
  for (const OptionalUnknown& o : fit.optional) {
    std::printf("optional %s: %s, free %.5g in [%.5g, %.5g]\n", o.name.c_str(),
                o.switched_on ? "on" : "off", o.value, o.ci95_low, o.ci95_high);
    EXPECT_FALSE(o.switched_on) << o.name << ": " << o.reason;
  }
  EXPECT_EQ(fit.unknowns.size(), static_cast<std::size_t>(kPistonUnknowns));
  // the held constants of this profile (first-order spool, ISO 6358 valve, polytropic
  // chambers; the bristle's are held only where the fit stays above 3 x the noise
  // floor, and this one does not): the log of the model's own plant puts each at the profile's value within
  // a few of its own standard deviations, far inside the stated range
  ASSERT_EQ(fit.held_constants.size(), 5u);
  for (const PistonFit::HeldSpread& h : fit.held_constants) {
    std::printf("held %s %.5g: log %.5g +- %.2g, combined %.5g +- %.2g (range sd %.2g)\n",
                h.key.c_str(), h.value, h.log_value, h.log_std_dev, h.combined_value,
                h.combined_std_dev, h.std_dev);
    EXPECT_LT(std::abs(h.log_value - h.value), 4.0 * h.log_std_dev) << h.key;
    EXPECT_LT(h.combined_std_dev, 0.1 * h.std_dev) << h.key;
  }
  // each interval: its parts in quadrature, the held one among them for the valve
  for (std::size_t i = 0; i < fit.interval.size(); ++i) {
    const IntervalParts& p = fit.interval[i];
    EXPECT_NEAR(p.total * p.total,
                p.robust * p.robust + p.mismatch * p.mismatch + p.minima * p.minima +
                    p.held * p.held,
                1e-9 * p.total * p.total)
        << i;
    EXPECT_EQ(p.held_by_constant.size(), 5u) << i;
  }
  for (int i = 0; i < 3; ++i) EXPECT_GT(fit.interval[i].held, 0.0) << fit.unknowns[i].name;
}

// a plant whose exhaust edges pass 0.6 of the supply edges' conductance, fitted from
// the profile's equal edges with the null offset a candidate too: the log supports the
// ratio, which is switched on and comes back within its interval; the null offset (none
// in the plant) stays off, and so does the subsonic index, tried since the fit without
// the candidates is far above the floor (the plant's is the profile's 0.5)
TEST(PistonFit, UnequalEdgesSwitchTheExhaustRatioOn) {
  pneumatics::ActuatorParams truth = ConfiguredPlant();
  truth.valve.exhaust_edge_ratio = 0.6;
  const LogSignals log = PrbsLog(truth, 10.0);
  pneumatics::ActuatorParams start = truth;
  start.valve.exhaust_edge_ratio = 1.0;
  PistonFitOptions options;
  options.optional_null_offset = true;
  // the leaks not tried: the fit without the ratio stays above 3 x the noise floor, where
  // by default they are; with them (measured) the ratio came back as 0.6027 +- 0.0045, the
  // supply leak switched on at 1.48 in [1.02, 1.94] though the plant's are the profile's
  // (it took part of the missing ratio's misfit), and the test took 177 s wall at load 11
  options.optional_leaks = PistonFitOptions::Leaks::kNever;
  const PistonFit fit = FitPistonModel(log, start, LogMass_kg(log), options);
  for (const OptionalUnknown& o : fit.optional) {
    std::printf("optional %s: %s, free %.5g in [%.5g, %.5g]; %s\n", o.name.c_str(),
                o.switched_on ? "on" : "off", o.value, o.ci95_low, o.ci95_high, o.reason.c_str());
  }
  ASSERT_EQ(fit.optional.size(), 3u);
  EXPECT_TRUE(fit.optional[0].switched_on) << fit.optional[0].reason;
  EXPECT_FALSE(fit.optional[1].switched_on) << fit.optional[1].reason;
  ASSERT_EQ(fit.optional[2].name, "subsonic_index");
  EXPECT_FALSE(fit.optional[2].switched_on) << fit.optional[2].reason;
  ASSERT_EQ(fit.unknowns.size(), static_cast<std::size_t>(kPistonUnknowns) + 1);
  ASSERT_EQ(fit.unknowns.back().name, "exhaust_edge_ratio");
  const double ratio = fit.values.back();
  const double half_width = fit.t_quantile * fit.std_error.back();
  std::printf("exhaust_edge_ratio %.5g +- %.2g, flow scale %.5g\n", ratio, half_width,
              fit.values[0]);
  EXPECT_LE(std::abs(ratio - 0.6), half_width);
  EXPECT_NEAR(ratio, 0.6, 0.03);
  EXPECT_NEAR(fit.values[0], 1.0, 0.03);
  // the fitted profile carries it for the simulation
  EXPECT_EQ(fit.params.valve.exhaust_edge_ratio, ratio);
}

// the fit with one optional unknown tried (`name`; restarts off: the start is the truth
// but for that unknown, so the fit starts near its minimum), on an 8 s log of `truth`
// from `start`
PistonFit FitWithCandidate(const pneumatics::ActuatorParams& truth,
                           const pneumatics::ActuatorParams& start, const std::string& name) {
  const LogSignals log = PrbsLog(truth, 8.0);
  PistonFitOptions options;
  options.restarts = 0;
  options.optional_polytropic_exponent = name == "polytropic_exponent";
  const PistonFit fit = FitPistonModel(log, start, LogMass_kg(log), options);
  for (const OptionalUnknown& o : fit.optional) {
    std::printf("optional %s: %s, free %.5g in [%.5g, %.5g]; %s\n", o.name.c_str(),
                o.switched_on ? "on" : "off", o.value, o.ci95_low, o.ci95_high, o.reason.c_str());
  }
  return fit;
}

// the candidate `name` of `fit`, or null
const OptionalUnknown* Candidate(const PistonFit& fit, const std::string& name) {
  for (const OptionalUnknown& o : fit.optional) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

// the plant's metering edges with the ISO 6358-1:2013 subsonic index 0.6 (a valve's,
// not the profile's sharp-orifice 0.5), the index tried by name: the log supports it,
// it is switched on, comes back within its interval and reaches the fitted profile
TEST(PistonFit, ASubsonicIndexAboveTheEllipseIsSwitchedOnAndGivenBack) {
  pneumatics::ActuatorParams truth = ConfiguredPlant();
  truth.valve.iso.subsonic_index = 0.6;
  const LogSignals log = PrbsLog(truth, 8.0);
  PistonFitOptions options;
  options.restarts = 0;
  options.optional_subsonic_index = PistonFitOptions::Tried::kOn;
  const PistonFit fit = FitPistonModel(log, ConfiguredPlant(), LogMass_kg(log), options);
  const OptionalUnknown* m = Candidate(fit, "subsonic_index");
  ASSERT_NE(m, nullptr);
  std::printf("subsonic_index: %s, free %.5g in [%.5g, %.5g]; cost %.3g x the floor\n",
              m->switched_on ? "on" : "off", m->value, m->ci95_low, m->ci95_high, fit.cost_ratio);
  EXPECT_TRUE(m->switched_on) << m->reason;
  ASSERT_EQ(fit.unknowns.back().name, "subsonic_index");
  const double value = fit.values.back();
  const double half_width = fit.t_quantile * fit.std_error.back();
  EXPECT_LE(std::abs(value - 0.6), half_width);
  EXPECT_NEAR(value, 0.6, 0.03);
  EXPECT_EQ(fit.params.valve.iso.subsonic_index, value);
  // the fit describes the log: the held rows no longer count the index
  for (const PistonFit::HeldSpread& h : fit.held_constants) {
    EXPECT_NE(h.key, "valve.subsonic_index");
  }
}

// the chambers' gas exchanging heat with the walls, as a polytropic exponent of 1.2 in
// the plant, fitted from the profile's adiabatic 1.4: the log supports it, it is
// switched on, comes back within its interval and reaches the fitted profile
TEST(PistonFit, APolytropicExponentBelowTheAdiabatIsSwitchedOnAndGivenBack) {
  pneumatics::ActuatorParams truth = ConfiguredPlant();
  truth.thermo.polytropic_exponent = 1.2;
  const PistonFit fit = FitWithCandidate(truth, ConfiguredPlant(), "polytropic_exponent");
  const OptionalUnknown* n = Candidate(fit, "polytropic_exponent");
  ASSERT_NE(n, nullptr);
  EXPECT_TRUE(n->switched_on) << n->reason;
  ASSERT_EQ(fit.unknowns.back().name, "polytropic_exponent");
  const double value = fit.values.back();
  const double half_width = fit.t_quantile * fit.std_error.back();
  std::printf("polytropic_exponent %.5g +- %.2g, delay %.4g ms\n", value, half_width,
              fit.delay_s * 1e3);
  EXPECT_LE(std::abs(value - 1.2), half_width);
  EXPECT_NEAR(value, 1.2, 0.05);
  EXPECT_EQ(fit.params.thermo.polytropic_exponent, value);
}

// the configured plant's adiabatic chambers: the exponent is not switched on
TEST(PistonFit, TheAdiabaticPlantKeepsItsPolytropicExponent) {
  const PistonFit fit = FitWithCandidate(ConfiguredPlant(), ConfiguredPlant(), "polytropic_exponent");
  const OptionalUnknown* n = Candidate(fit, "polytropic_exponent");
  ASSERT_NE(n, nullptr);
  EXPECT_FALSE(n->switched_on) << n->reason;
  EXPECT_EQ(fit.params.thermo.polytropic_exponent, 1.4);
}

// the candidates' names, each followed by a space
std::string CandidateNames(const std::vector<CalibrationUnknown>& candidates) {
  std::string out;
  for (const CalibrationUnknown& u : candidates) out += u.name + " ";
  return out;
}

// the leaks are candidates with the subsonic index after the structure step, where the
// fit in the structure kept stays above restart_cost_ratio x the noise floor (the
// structure step's gate), with the others on every log with kAlways, never with kNever;
// not with the linear flow law (no leaks), nor a leak the profile has none of
TEST(PistonFit, TheLeaksAreTriedWhereTheFitStaysAboveTheFloor) {
  const pneumatics::ActuatorParams base = ConfiguredPlant();
  const auto after = CandidateRound::kAfterStructure;
  PistonFitOptions options;  // restart_cost_ratio 3
  EXPECT_EQ(CandidateNames(PistonCandidates(base, options, 2.9)), "exhaust_edge_ratio ");
  EXPECT_EQ(CandidateNames(PistonCandidates(base, options, 3.1)), "exhaust_edge_ratio ");
  EXPECT_EQ(CandidateNames(PistonCandidates(base, options, 2.9, after)), "");
  EXPECT_EQ(CandidateNames(PistonCandidates(base, options, 3.1, after)),
            "subsonic_index leak_supply_scale leak_exhaust_scale ");
  options.optional_leaks = PistonFitOptions::Leaks::kNever;
  EXPECT_EQ(CandidateNames(PistonCandidates(base, options, 30.0)), "exhaust_edge_ratio ");
  EXPECT_EQ(CandidateNames(PistonCandidates(base, options, 30.0, after)), "subsonic_index ");
  options.optional_leaks = PistonFitOptions::Leaks::kAlways;
  EXPECT_EQ(CandidateNames(PistonCandidates(base, options, 0.5)),
            "exhaust_edge_ratio leak_supply_scale leak_exhaust_scale ");
  pneumatics::ActuatorParams sealed = base;
  sealed.valve.leak_conductance_supply_m3_per_s_pa = 0.0;
  EXPECT_EQ(CandidateNames(PistonCandidates(sealed, options, 0.5)),
            "exhaust_edge_ratio leak_exhaust_scale ");
  pneumatics::ActuatorParams linear = base;
  linear.valve.flow_model = pneumatics::ValveFlowModel::kLinear;
  EXPECT_EQ(CandidateNames(PistonCandidates(linear, options, 30.0)), "exhaust_edge_ratio ");
  EXPECT_EQ(CandidateNames(PistonCandidates(linear, options, 30.0, after)), "");
  options.optional_unknowns = false;
  EXPECT_TRUE(PistonCandidates(base, options, 30.0).empty());
  EXPECT_TRUE(PistonCandidates(base, options, 30.0, after).empty());
}

// the Stribeck curve's shape is a candidate after the structure step where friction_shape
// asks, the fit stays above restart_cost_ratio x the noise floor and the friction is the
// chain's: where the chain holds the mechanical fit's friction it is not declared at all;
// nor with the viscous law (no dry friction to shape)
TEST(PistonFit, TheStribeckCurvesShapeIsACandidateOnlyWhereTheChainFitsTheFriction) {
  const pneumatics::ActuatorParams base = ConfiguredPlant();
  const auto after = CandidateRound::kAfterStructure;
  PistonFitOptions options;  // restart_cost_ratio 3
  options.optional_leaks = PistonFitOptions::Leaks::kNever;
  EXPECT_EQ(CandidateNames(PistonCandidates(base, options, 30.0, after)), "subsonic_index ");
  options.friction_shape = true;
  EXPECT_EQ(CandidateNames(PistonCandidates(base, options, 30.0, after)),
            "subsonic_index stribeck_velocity_m_per_s stribeck_exponent ");
  EXPECT_EQ(CandidateNames(PistonCandidates(base, options, 30.0, after, true)),
            "subsonic_index stribeck_velocity_m_per_s stribeck_exponent ");
  EXPECT_EQ(CandidateNames(PistonCandidates(base, options, 30.0, after, false)), "subsonic_index ");
  EXPECT_EQ(CandidateNames(PistonCandidates(base, options, 2.9, after, true)), "");
  // the first round never holds them
  EXPECT_EQ(CandidateNames(PistonCandidates(base, options, 30.0)), "exhaust_edge_ratio ");
  pneumatics::ActuatorParams viscous = base;
  viscous.friction.model = pneumatics::FrictionModel::kViscous;
  EXPECT_EQ(CandidateNames(PistonCandidates(viscous, options, 30.0, after, true)), "subsonic_index ");
}

// the configured plant's two leaks at 1.5 x the profile's, fitted from the profile's
// with the leaks tried on every log (restarts off: the start is the truth but for
// them; the structure step off, the leaks' own test): both are switched on and come
// back within their intervals, they are no longer held, and the fitted profile carries
// them for the simulation
TEST(PistonFit, LeaksOneAndAHalfTimesTheProfilesAreSwitchedOnAndGivenBack) {
  pneumatics::ActuatorParams truth = ConfiguredPlant();
  truth.valve.leak_conductance_supply_m3_per_s_pa *= 1.5;
  truth.valve.leak_conductance_exhaust_m3_per_s_pa *= 1.5;
  const LogSignals log = PrbsLog(truth, 8.0);
  PistonFitOptions options;
  options.restarts = 0;
  options.structure = false;
  options.optional_leaks = PistonFitOptions::Leaks::kAlways;
  const pneumatics::ActuatorParams start = ConfiguredPlant();
  const PistonFit fit = FitPistonModel(log, start, LogMass_kg(log), options);
  for (const OptionalUnknown& o : fit.optional) {
    std::printf("optional %s: %s, free %.5g in [%.5g, %.5g]; %s\n", o.name.c_str(),
                o.switched_on ? "on" : "off", o.value, o.ci95_low, o.ci95_high, o.reason.c_str());
  }
  std::printf("cost %.3g x the floor, flow %.5g\n", fit.cost_ratio, fit.values[0]);
  const auto index_of = [&](const std::string& name) {
    std::size_t i = 0;
    while (i < fit.unknowns.size() && fit.unknowns[i].name != name) ++i;
    return i;
  };
  for (const char* name : {"leak_supply_scale", "leak_exhaust_scale"}) {
    const OptionalUnknown* o = Candidate(fit, name);
    ASSERT_NE(o, nullptr) << name;
    EXPECT_TRUE(o->switched_on) << name << ": " << o->reason;
    const std::size_t i = index_of(name);
    ASSERT_LT(i, fit.unknowns.size()) << name;
    const double half_width = fit.t_quantile * fit.interval[i].total;
    std::printf("%s %.5g +- %.2g (truth 1.5)\n", name, fit.values[i], half_width);
    EXPECT_LE(std::abs(fit.values[i] - 1.5), half_width) << name;
    EXPECT_NEAR(fit.values[i], 1.5, 0.3) << name;
  }
  // fitted, neither leak is among the held constants; the profile carries both, each
  // the fitted share of the fitted supply edge
  for (const PistonFit::HeldSpread& h : fit.held_constants) {
    EXPECT_EQ(h.key.find("leak"), std::string::npos) << h.key;
  }
  const double edge = fit.params.valve.sonic_conductance_m3_per_s_pa /
                      start.valve.sonic_conductance_m3_per_s_pa;
  const std::size_t supply = index_of("leak_supply_scale");
  const std::size_t exhaust = index_of("leak_exhaust_scale");
  ASSERT_LT(supply, fit.values.size());
  ASSERT_LT(exhaust, fit.values.size());
  EXPECT_NEAR(fit.params.valve.leak_conductance_supply_m3_per_s_pa,
              edge * fit.values[supply] * start.valve.leak_conductance_supply_m3_per_s_pa,
              1e-9 * start.valve.leak_conductance_supply_m3_per_s_pa);
  EXPECT_NEAR(fit.params.valve.leak_conductance_exhaust_m3_per_s_pa,
              edge * fit.values[exhaust] * start.valve.leak_conductance_exhaust_m3_per_s_pa,
              1e-9 * start.valve.leak_conductance_exhaust_m3_per_s_pa);
}

// the Stribeck curve's shape (PistonFitOptions::friction_shape): a plant whose curve is
// the exponential at 10 mm/s, fitted from the profile's Gaussian at 20 mm/s; the step's
// gate (the cost above restart_cost_ratio x the noise floor) opened by a ratio of 0, the
// structure step and the restarts off (the start is the truth but for the curve). Both
// are tried and at least the exponent is switched on with the truth in its interval; at
// the noise floor (the ConfiguredPlant test) the step tries nothing
TEST(PistonFit, TheStribeckCurvesShapeIsFreedAndGivenBack) {
  pneumatics::ActuatorParams truth = ConfiguredPlant();
  truth.friction.stribeck_exponent = 1.0;
  truth.friction.stribeck_velocity_m_per_s = 0.01;
  const LogSignals log = PrbsLog(truth, 8.0);
  PistonFitOptions options;
  options.restarts = 0;
  options.structure = false;
  options.restart_cost_ratio = 0.0;
  options.friction_shape = true;
  // the curve's own test: the other candidates of its round held out
  options.optional_subsonic_index = PistonFitOptions::Tried::kOff;
  options.optional_leaks = PistonFitOptions::Leaks::kNever;
  const PistonFit fit = FitPistonModel(log, ConfiguredPlant(), LogMass_kg(log), options);
  const OptionalUnknown* vs = Candidate(fit, "stribeck_velocity_m_per_s");
  const OptionalUnknown* delta = Candidate(fit, "stribeck_exponent");
  ASSERT_NE(vs, nullptr);
  ASSERT_NE(delta, nullptr);
  for (const OptionalUnknown* o : {vs, delta}) {
    std::printf("optional %s: %s, free %.5g in [%.5g, %.5g]; %s\n", o->name.c_str(),
                o->switched_on ? "on" : "off", o->value, o->ci95_low, o->ci95_high,
                o->reason.c_str());
  }
  EXPECT_TRUE(delta->switched_on) << delta->reason;
  EXPECT_LE(delta->ci95_low, 1.0);
  EXPECT_GE(delta->ci95_high, 1.0);
  // the fitted profile carries what was switched on
  EXPECT_EQ(fit.params.friction.stribeck_exponent == 2.0, !delta->switched_on);
  EXPECT_EQ(fit.params.friction.stribeck_velocity_m_per_s == 0.02, !vs->switched_on);
  std::printf("F_c %.4g (truth %.4g), C_f %.4g (truth %.4g), cost %.3g x the floor\n",
              fit.values[3], truth.friction.coulomb_n, fit.values[5],
              truth.friction.viscous_n_s_per_m, fit.cost_ratio);
}

// the configured plant with the chambers' energy balance (temperature states, wall heat
// 30 W/(m2 K)): the gas the PRBS heats and cools is not at the supply's temperature
// when a segment starts, and the fit's segments run their chambers in over the log
// before them (PistonFitOptions::energy_run_in_s). At the truth, the held-out pressures'
// prediction from the run-in's temperatures against the supply's; from the perturbed
// start, the flow, the dead zones, the friction and the delay come back within their
// intervals (the supply's temperature at each start, energy_run_in_s 0, missed them:
// docs/identify.md, "The energy model's start state")
pneumatics::ActuatorParams EnergyPlant() {
  pneumatics::ActuatorParams p = ConfiguredPlant();
  p.thermo.model = pneumatics::ThermoModel::kEnergy;
  return p;
}

TEST(PistonFit, TheEnergyModelsChambersRunInAndGiveThePlantBack) {
  const pneumatics::ActuatorParams truth = EnergyPlant();
  const LogSignals log = PrbsLog(truth, 8.0);
  // at the truth: every segment from the supply's temperature (main's start) against the
  // run-in's (0.0364 against 0.0174 when written; 1 s run in as far as 3 s does)
  PistonFitOptions at_supply;
  at_supply.energy_run_in_s = 0.0;
  const PistonPrediction from_supply = PredictPistonLog(log, truth, LogMass_kg(log), at_supply);
  const PistonPrediction run_in = PredictPistonLog(log, truth, LogMass_kg(log));
  std::printf("at the truth, NRMSE y / p: supply temperature %.4f / %.4f, run-in %.4f / %.4f\n",
              from_supply.nrmse_y, from_supply.nrmse_p, run_in.nrmse_y, run_in.nrmse_p);
  EXPECT_LT(run_in.nrmse_p, 0.6 * from_supply.nrmse_p);
  EXPECT_LT(run_in.nrmse_y, 0.6 * from_supply.nrmse_y);
  // the fit from the perturbed start (from the supply's temperature it ended at 5.6 x
  // the noise floor: flow +5.6 %, dead zones +7.2 / +5.9 %, F_c +26 %, C_f -69 %, the
  // delay 5.568 ms; within its intervals, which the mismatch had widened 10-30 x)
  const PistonFit fit = FitPistonModel(log, PerturbedStart(truth), LogMass_kg(log));
  const double truths[] = {1.0 / 0.7, truth.valve.dead_zone_fraction,
                           truth.valve.dead_zone_negative_fraction, truth.friction.coulomb_n,
                           truth.friction.static_n - truth.friction.coulomb_n,
                           truth.friction.viscous_n_s_per_m};
  // the relative errors allowed: flow and dead zones 2 %, F_c 10 %, F_s - F_c 20 %, C_f 20 %
  const double allowed[] = {0.02, 0.02, 0.02, 0.10, 0.20, 0.20};
  std::printf("cost %.3g x the noise floor\n", fit.cost_ratio);
  for (int i = 0; i < kPistonUnknowns; ++i) {
    const double half = fit.t_quantile * fit.interval[i].total;
    std::printf("%s = %.5g +- %.2g (truth %.5g, %+.1f %%)%s\n", fit.unknowns[i].name.c_str(),
                fit.values[i], half, truths[i], 100.0 * (fit.values[i] / truths[i] - 1.0),
                fit.at_bound[i] ? " at bound" : "");
    EXPECT_FALSE(fit.at_bound[i]) << fit.unknowns[i].name;
    EXPECT_LE(std::abs(fit.values[i] - truths[i]), half) << fit.unknowns[i].name;
    EXPECT_NEAR(fit.values[i] / truths[i], 1.0, allowed[i]) << fit.unknowns[i].name;
  }
  const double delay_half = fit.t_quantile * fit.interval.back().total;  // the delay's, the last
  std::printf("delay %.4g +- %.2g ms (truth %.4g)\n", fit.delay_s * 1e3, delay_half * 1e3,
              truth.loop_delay_s * 1e3);
  EXPECT_LE(std::abs(fit.delay_s - truth.loop_delay_s), delay_half);
  EXPECT_NEAR(fit.delay_s, truth.loop_delay_s, 0.2e-3);
  EXPECT_LT(fit.cost_ratio, 2.0);
}

struct Pose {
  double mass_kg;
  double q3_m;
  double q4_rad;
};
constexpr Pose kPoses[] = {{86.5, 0.0, 2.817}, {134.0, 0.25, 2.817}, {180.5, 0.3, 0.1185}};

struct Perturbation {
  double kq;
  double cf;
};

class PistonIdealPlant : public ::testing::TestWithParam<std::tuple<int, Perturbation>> {};

// the ideal plant (linear k_q flow, no dead zone or leakage, viscous friction) with k_q
// x1.5 and C_f x0.7, and with k_q x0.7 and C_f x1.5, at the paper's three poses: the
// piston model's flow gain and viscous friction come back within 5 % from the unscaled
// start, and no loop delay. The second (a slow, heavily damped free piston under the
// 0.1 V PRBS) found 10-12 physics steps of delay when delays were compared at fixed
// parameters: the start's gain, 1.4 x the truth's, looks best delayed, and the
// segments' start corrections fitted at that delay then favour it. The logs are 8 s: on
// 4 s the 180.5 kg case's flow gain scattered 0.70-0.79 of the truth over five sensor-noise
// seeds (up to 12 % off), on 8 s within 2.8 % (docs/pneumatics.md)
TEST_P(PistonIdealPlant, RecoversTheScaledFlowGainAndViscousFriction) {
  const Pose& pose = kPoses[std::get<0>(GetParam())];
  const Perturbation f = std::get<1>(GetParam());
  experiment::ExperimentSpec spec = PrbsExcitation(8.0);
  spec.joint3 = control::Trajectory::Constant(pose.q3_m);
  spec.joint4 = control::Trajectory::Constant(pose.q4_rad);
  const pneumatics::ActuatorParams start = sim::IdealisedParams(spec.pneumatics);
  spec.pneumatics = start;
  spec.pneumatics.valve.flow_gain_kg_per_s_v *= f.kq;
  spec.pneumatics.friction.viscous_n_s_per_m *= f.cf;
  pneumarm::testing::UseSmallPrbs(&spec);
  const LogSignals log = RunLog(spec, "ideal plant");
  const PistonFit fit = FitPistonModel(log, start, LogMass_kg(log));
  std::printf("| %.1f | %.1f | %.1f | %.4f | %.1f / %.1f | %d | %.4f |\n", pose.mass_kg, f.kq, f.cf,
              fit.values[0], fit.values[5], spec.pneumatics.friction.viscous_n_s_per_m,
              fit.delay_steps, fit.nrmse_y_validation);
  EXPECT_NEAR(LogMass_kg(log), pose.mass_kg, 0.01 * pose.mass_kg);
  EXPECT_NEAR(fit.values[0] / f.kq, 1.0, 0.05);
  EXPECT_NEAR(fit.values[5] / spec.pneumatics.friction.viscous_n_s_per_m, 1.0, 0.05);
  EXPECT_LE(fit.delay_s, 0.45e-3);
  // a viscous friction alone: the chain's fit, not the force balance's (whose law has the
  // dry friction this profile lacks; held, it had put C_f 6-9 % off on three of the six
  // logs and the flow gain beyond 5 % on a fourth)
  EXPECT_EQ(fit.friction_from, kFrictionChainViscous);
  // the profile's delays are whole periods and halved steps down to a physics step,
  // sorted, each tried once
  ASSERT_GE(fit.delay_profile.size(), 3u);
  for (std::size_t i = 1; i < fit.delay_profile.size(); ++i) {
    EXPECT_GT(fit.delay_profile[i].first, fit.delay_profile[i - 1].first + 0.4e-3);
  }
}

INSTANTIATE_TEST_SUITE_P(MassesAndPerturbations, PistonIdealPlant,
                         ::testing::Combine(::testing::Values(0, 1, 2),
                                            ::testing::Values(Perturbation{1.5, 0.7},
                                                              Perturbation{0.7, 1.5})));

LogSignals SyntheticLog(std::size_t rows, bool pressures) {
  LogSignals s;
  s.file = "synthetic.csv";
  s.period_s = 1.8e-3;
  for (std::size_t k = 0; k < rows; ++k) {
    s.t_s.push_back(k * s.period_s);
    s.u_v.push_back((k / 20) % 2 == 0 ? 0.5 : -0.5);
    s.y_m.push_back(0.225);
    if (pressures) {
      s.p1_pa.push_back(3.85e5);
      s.p2_pa.push_back(3.85e5);
    }
  }
  return s;
}

// the same log fitted twice on two threads gives the same estimates, intervals and
// delay to the last bit (Ceres' solve on several threads summed in the order its threads
// finished: the fourth digit moved run to run)
// the friction from the force balance (FrictionSource::kForceBalance): on the configured
// plant's 20 s log of the friction's excitation (100 ms bits) the force balance pins C_f,
// and F_c and C_f are its own, their intervals holding the truth, while the chain fits
// the valve, the breakaway and the delay from a start away from them; on 8 s of the 40 ms
// PRBS it does not pin C_f and the chain fits all six
TEST(PistonFit, TheForceBalancesFrictionIsHeldWhereItPinsTheViscousFriction) {
  experiment::ExperimentSpec spec =
      experiment::LoadExperiment(pneumarm::testing::FrictionExperimentFile());
  spec.duration_s = 20.0;
  const pneumatics::ActuatorParams truth = spec.pneumatics;
  const LogSignals log = RunLog(spec, "excitation_friction_134");
  PistonFitOptions options;
  options.friction_from = PistonFitOptions::FrictionSource::kForceBalance;
  const PistonFit fit = FitPistonModel(log, PerturbedStart(truth), LogMass_kg(log), options);
  EXPECT_EQ(fit.friction_from, kFrictionForceBalance);
  // the configured plant's curve is the profile's own, which the force balance admits
  EXPECT_EQ(fit.friction_curve, "the profile's, admissible to the force balance");
  const auto value_of = [&fit](const std::string& name, double* half) {
    for (std::size_t i = 0; i < fit.unknowns.size(); ++i) {
      if (fit.unknowns[i].name != name) continue;
      *half = fit.t_quantile * fit.interval[i].total;
      std::printf("%s = %.5g +- %.3g %s\n", name.c_str(), fit.values[i], *half,
                  fit.unknowns[i].unit.c_str());
      return fit.values[i];
    }
    ADD_FAILURE() << name << " is not among the estimates";
    return 0.0;
  };
  double half = 0.0;
  const double coulomb = value_of("coulomb_n", &half);
  EXPECT_NEAR(coulomb / truth.friction.coulomb_n, 1.0, 0.05);
  EXPECT_LT(std::abs(coulomb - truth.friction.coulomb_n), half);
  const double viscous = value_of("viscous_n_s_per_m", &half);
  EXPECT_NEAR(viscous / truth.friction.viscous_n_s_per_m, 1.0, 0.05);
  EXPECT_LT(std::abs(viscous - truth.friction.viscous_n_s_per_m), half);
  EXPECT_NEAR(value_of("dead_zone_positive_fraction", &half) / truth.valve.dead_zone_fraction,
              1.0, 0.10);
  EXPECT_NEAR(value_of("dead_zone_negative_fraction", &half) /
                  truth.valve.dead_zone_negative_fraction,
              1.0, 0.10);
  EXPECT_NEAR(value_of("flow_gain_scale", &half) * 0.7, 1.0, 0.05);
  EXPECT_NEAR(fit.delay_s, truth.loop_delay_s, 0.9e-3);
  // the breakaway: the force balance's F_c with the chain's excess
  const double excess = value_of("static_excess_n", &half);
  EXPECT_DOUBLE_EQ(fit.static_n, coulomb + excess);
  EXPECT_NEAR(fit.static_n / truth.friction.static_n, 1.0, 0.20);
  // the simulation the fit ends at holds the force balance's friction
  EXPECT_EQ(fit.params.friction.coulomb_n, coulomb);
  EXPECT_EQ(fit.params.friction.viscous_n_s_per_m, viscous);
  EXPECT_LT(fit.nrmse_y_validation, 0.1);

  const LogSignals slow = PrbsLog(truth, 8.0);
  const PistonFit chain = FitPistonModel(slow, truth, LogMass_kg(slow), options);
  EXPECT_EQ(chain.friction_from, kFrictionChainNotPinned);
  EXPECT_EQ(chain.unknowns.size(), static_cast<std::size_t>(kPistonUnknowns));
  EXPECT_EQ(chain.unknowns[3].name, "coulomb_n");
}

TEST(PistonFit, TheSameLogTwiceGivesTheSameFitToTheBit) {
  // the ideal plant with k_q x1.5 at 134 kg (PistonIdealPlant/2's case, 4 s): a fit of
  // about a second
  experiment::ExperimentSpec spec = PrbsExcitation(4.0);
  spec.joint3 = control::Trajectory::Constant(0.25);
  spec.joint4 = control::Trajectory::Constant(2.817);
  const pneumatics::ActuatorParams start = sim::IdealisedParams(spec.pneumatics);
  spec.pneumatics = start;
  spec.pneumatics.valve.flow_gain_kg_per_s_v *= 1.5;
  pneumarm::testing::UseSmallPrbs(&spec);
  const LogSignals log = RunLog(spec, "ideal plant");
  PistonFitOptions options;
  options.threads = 2;
  const PistonFit a = FitPistonModel(log, start, LogMass_kg(log), options);
  const PistonFit b = FitPistonModel(log, start, LogMass_kg(log), options);
  for (int i = 0; i < kPistonUnknowns; ++i) {
    EXPECT_EQ(a.values[i], b.values[i]) << a.unknowns[i].name;
    EXPECT_EQ(a.std_error[i], b.std_error[i]) << a.unknowns[i].name;
  }
  EXPECT_EQ(a.delay_s, b.delay_s);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.nrmse_y_validation, b.nrmse_y_validation);
}

// a final fit stopped short of its minimum (one Levenberg-Marquardt iteration, the
// profile's fits one each) is
// taken there by Gauss-Newton steps from its end, and ends where the fit let run to its
// tolerance ends, within a small share of a standard error; a fit that converged takes
// no such step
TEST(PistonFit, AFitStoppedShortIsTakenToItsMinimum) {
  // the configured plant (dead zones, LuGre friction), 8 s, from the perturbed start
  const pneumatics::ActuatorParams truth = ConfiguredPlant();
  const LogSignals log = PrbsLog(truth, 8.0);
  const pneumatics::ActuatorParams start = PerturbedStart(truth);
  PistonFitOptions options;
  options.optional_unknowns = false;
  options.restarts = 0;
  const PistonFit full = FitPistonModel(log, start, LogMass_kg(log), options);
  EXPECT_TRUE(full.converged);
  EXPECT_LE(full.final_step_length, kConvergedStepLength);
  options.max_iterations = 1;
  options.profile_screen_iterations = 1;
  options.profile_iterations = 1;
  const PistonFit cut = FitPistonModel(log, start, LogMass_kg(log), options);
  std::printf("full: step %.3g sd, %d Gauss-Newton steps; cut short: %d steps, step %.3g sd\n",
              full.final_step_length, full.continuations, cut.continuations,
              cut.final_step_length);
  EXPECT_GE(cut.continuations, 1);
  EXPECT_TRUE(cut.converged);
  EXPECT_LE(cut.final_step_length, kConvergedStepLength);
  for (int i = 0; i < kPistonUnknowns; ++i) {
    if (full.at_bound[i]) continue;
    EXPECT_NEAR(cut.values[i], full.values[i], 0.5 * full.std_error_white[i] + 1e-12)
        << full.unknowns[i].name;
  }
  EXPECT_NEAR(cut.delay_s, full.delay_s, 0.5 * full.delay_std_error_white_s + 1e-9);
}

TEST(PistonFit, RefusesALogWithoutPressures) {
  const pneumatics::ActuatorParams p = ConfiguredPlant();
  try {
    FitPistonModel(SyntheticLog(3000, false), p, 134.0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("synthetic.csv: the log has no columns 'p1' and 'p2'"),
              std::string::npos)
        << e.what();
  }
}

TEST(PistonFit, RefusesALogTooShortForItsSegments) {
  const pneumatics::ActuatorParams p = ConfiguredPlant();
  // 1.26 s: one fitted segment of 1 s
  try {
    FitPistonModel(SyntheticLog(700, true), p, 134.0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too short for the piston model"), std::string::npos)
        << e.what();
  }
}

TEST(PistonFit, RefusesAMassThatIsNotPositive) {
  EXPECT_THROW(FitPistonModel(SyntheticLog(3000, true), ConfiguredPlant(), 0.0), InputError);
}

TEST(PistonFit, TheMassComesFromTheLogOrNowhere) {
  LogSignals s = SyntheticLog(10, true);
  EXPECT_THROW(LogMass_kg(s), InputError);
  s.mass_kg = {134.0, 134.2};
  EXPECT_DOUBLE_EQ(LogMass_kg(s), 134.1);
}

TEST(PistonFit, SegmentSimulationHoldsAStuckPiston) {
  // inside the dead zone with equal pressures nothing moves: the simulation keeps y and
  // the pressures at the measured start (leaks balance at P0)
  LogSignals s = SyntheticLog(600, true);
  for (double& u : s.u_v) u = 0.1;
  std::vector<double> y(600), pa(600), pb(600);
  SimulatePistonSegment(ConfiguredPlant(), 134.0, s, 0, 600, 4, 0, 0.0, y.data(), pa.data(),
                        pb.data());
  EXPECT_NEAR(y.back(), 0.225, 1e-6);
  EXPECT_NEAR(pa.back(), 3.85e5, 2e3);
  EXPECT_NEAR(pb.back(), 3.85e5, 2e3);
  // out of the dead zone toward P->A chamber A fills, B empties, the piston moves to +y
  for (double& u : s.u_v) u = 1.0;
  SimulatePistonSegment(ConfiguredPlant(), 134.0, s, 0, 600, 4, 0, 0.0, y.data(), pa.data(),
                        pb.data());
  EXPECT_GT(pa.back(), 3.85e5 + 1e4);
  EXPECT_LT(pb.back(), 3.85e5 - 1e4);
  EXPECT_GT(y.back(), 0.225 + 1e-3);
}

TEST(PistonFit, TheDelayShiftsTheResponseByItsValue) {
  LogSignals s = SyntheticLog(200, true);
  for (std::size_t k = 0; k < s.u_v.size(); ++k) s.u_v[k] = k < 50 ? 0.0 : 2.0;
  std::vector<double> y0(200), pa0(200), pb0(200), y1(200), pa1(200), pb1(200);
  const pneumatics::ActuatorParams p = ConfiguredPlant();
  SimulatePistonSegment(p, 134.0, s, 0, 200, 4, 0, 0.0, y0.data(), pa0.data(), pb0.data());
  SimulatePistonSegment(p, 134.0, s, 0, 200, 4, 3.6e-3, 0.0, y1.data(), pa1.data(), pb1.data());
  // 8 physics steps are 2 rows: the delayed pressure is the undelayed one 2 rows earlier
  for (std::size_t k = 60; k < 100; ++k) EXPECT_NEAR(pa1[k], pa0[k - 2], 50.0) << k;
  // a delay between physics steps lies between its neighbours: 3.8 ms between 3.6 and 4.05
  std::vector<double> y2(200), pa2(200), pb2(200), y3(200), pa3(200), pb3(200);
  SimulatePistonSegment(p, 134.0, s, 0, 200, 4, 3.8e-3, 0.0, y2.data(), pa2.data(), pb2.data());
  SimulatePistonSegment(p, 134.0, s, 0, 200, 4, 4.05e-3, 0.0, y3.data(), pa3.data(), pb3.data());
  int between = 0;
  for (std::size_t k = 60; k < 100; ++k) {
    EXPECT_LE(std::min(pa1[k], pa3[k]) - 1.0, pa2[k]) << k;
    EXPECT_GE(std::max(pa1[k], pa3[k]) + 1.0, pa2[k]) << k;
    between += pa2[k] != pa1[k] && pa2[k] != pa3[k];
  }
  EXPECT_GT(between, 30);
}

// the simulator (MuJoCo, control/loop_delay in Simulation::Step) and the fit's piston
// simulation (the same LoopDelay per physics step) on one delayed step of the valve:
// their chamber pressures agree, at 8.6 ms and at 9.4 ms, far closer than the two
// delays' responses (which rounding to whole physics steps would not tell apart:
// 19.1 and 20.9 steps); the frozen-loop side is tests/sweep/frozen_loop_test.cpp
TEST(PistonFit, TheSimulatorAndTheFitAgreeOnADelayedStep) {
  std::vector<std::vector<double>> sim_pa, fit_pa;
  for (double delay_s : {8.6e-3, 9.4e-3}) {
    experiment::ExperimentSpec spec = PrbsExcitation(0.2);
    spec.pneumatics = ConfiguredPlant();
    spec.pneumatics.loop_delay_s = delay_s;
    spec.sensors.position_noise_std_m = 0.0;
    spec.sensors.position_resolution_m = 0.0;
    spec.sensors.pressure_noise_std_pa = 0.0;
    spec.sensors.pressure_resolution_pa = 0.0;
    spec.position_hold_gain_v_per_m = 0.0;
    spec.valve_schedule = {{0.0, 0.0099, 0.0, 0.0}, {0.0099, 0.2, 1.5, 1.5}};
    const std::vector<io::LogRow> rows = pneumarm::testing::RunRows(spec);
    LogSignals log;
    log.file = "delayed step";
    for (const io::LogRow& r : rows) {
      log.t_s.push_back(r.t_s);
      log.u_v.push_back(r.u_v);
      log.y_m.push_back(r.y_m);
      log.p1_pa.push_back(r.p1_pa);
      log.p2_pa.push_back(r.p2_pa);
    }
    log.period_s = 1.8e-3;
    log.piece_starts = {0};
    const std::size_t n = log.t_s.size();
    std::vector<double> y(n), pa(n), pb(n);
    SimulatePistonSegment(spec.pneumatics, rows.front().me_steiner_kg, log, 0, n, 4, delay_s, 0.0,
                          y.data(), pa.data(), pb.data());
    sim_pa.push_back(log.p1_pa);
    fit_pa.push_back(pa);
  }
  double agree = 0.0, apart = 0.0;
  for (std::size_t k = 0; k < 40; ++k) {  // the first 72 ms: the chambers filling
    for (int d = 0; d < 2; ++d) agree = std::max(agree, std::abs(sim_pa[d][k] - fit_pa[d][k]));
    apart = std::max(apart, std::abs(sim_pa[0][k] - sim_pa[1][k]));
  }
  std::printf("delayed step: simulator vs fit %.1f Pa, 8.6 vs 9.4 ms %.1f Pa\n", agree, apart);
  EXPECT_GT(apart, 1000.0);
  EXPECT_LT(agree, 0.1 * apart);
}

// The coverage study's small version (tests/support/piston_coverage; the full one is
// BM_PistonCoverage): the first rigs of the prior, on short logs of the PRBS excitation,
// fitted from robot.yaml's values; the 95 % intervals must hold the truth in at least
// kCoverageRequired of the counted cases (docs/identify.md, "Coverage of the intervals").
// Before the fit stepped the coupling of the pneumatic and the rigid step as the
// simulator does (pneumatics::StateAtPosition), intervals of a width the data allow
// missed errors of the two integrations' difference
constexpr int kCoverageRigs = 2;
constexpr double kCoverageLog_s = 8.0;
constexpr double kCoverageRequired = 0.8;
TEST(PistonFit, TheIntervalsHoldTheTruthOnRigsOfThePrior) {
  const pneumatics::ActuatorParams nominal = PrbsExcitation(1.0).pneumatics;
  pneumarm::testing::CoverageTally tally;
  for (const pneumarm::testing::CoverageRig& rig :
       pneumarm::testing::CoverageRigs(0, kCoverageRigs, kCoverageLog_s)) {
    const LogSignals log = RunLog(rig.spec, "coverage rig " + std::to_string(rig.index));
    tally.Add(rig, FitPistonModel(log, nominal, LogMass_kg(log)));
  }
  std::printf("intervals holding the truth: %d of %d\n", tally.Covered(), tally.Counted());
  EXPECT_GE(tally.Counted(), 4 * kCoverageRigs);  // most estimates are off their bounds
  EXPECT_GE(tally.Share(), kCoverageRequired);
}

}  // namespace
}  // namespace pneumarm::identify
