#pragma once
// The piston's friction from the measured chamber pressures: a mechanical output-error
// fit. The log's p1 and p2 (interpolated linearly in time within each row's interval)
// give the chamber force A (p1 - p2) that pneumatics::PistonForce_n computes from a
// state holding them; with the project's friction model (pneumatics' LuGre bristle,
// stepped at each physics step's start velocity in the profile's sub-steps, the
// rigid step semi-implicit Euler as MuJoCo's, coupled as the simulator couples them)
// it drives a piston of the equivalent mass m_E, per segment from the measured
// position with a start velocity fitted per segment (eliminated by the Schur
// complement). F_c, F_s - F_c, C_f (and, where its interval says the log supports
// it, the Stribeck velocity) are fitted to the measured position by Ceres.
//
// Why: the whole-chain fit (identify/piston_fit) simulates valve, chambers, force and
// piston; its friction is the cheapest knob for a force error of the simulated
// pressures, so it absorbs the gas model's, the flow law's and the spool's mismatch
// (docs/identify.md, "The reference rig"). Driven by the measured pressures, the
// friction sees none of that: only the sensors' noise, the mass and the friction law.
//
// The intervals are the piston fit's (identify/fit_uncertainty): cluster-robust over
// the segments, the jackknife, and a mismatch part from the slow against the fast rows,
// the extending against the retracting, the first against the second half.

#include <cstddef>
#include <string>
#include <vector>

#include "pneumarm/identify/calibration.hpp"
#include "pneumarm/identify/log_signals.hpp"
#include "pneumarm/identify/piston_fit.hpp"
#include "pneumarm/pneumatics/pneumatic_actuator.hpp"

namespace pneumarm::identify {

struct FrictionFitOptions {
  double validation_fraction = 0.25;  // the last part of the log left out (the piston fit's) [-]
  double segment_s = 1.0;             // length of each simulated segment [s]
  int steps_per_period = 4;           // physics steps per sample (the run's 0.45 ms at 1.8 ms)
  int max_iterations = 100;           // Levenberg-Marquardt iterations
  // the Stribeck velocity a candidate: fitted with the three and kept where its 95 %
  // interval excludes the profile's value (the piston fit's optional unknowns' test)
  bool stribeck_candidate = true;
  // fits from seeded starts beside the profile's (each friction force and C_f times a
  // log-uniform factor in 1/2..2, the bristle stiffness in 10^-0.5..10^1.5 of it), the
  // least cost kept: the cost has local minima in the friction
  int restarts = 3;
  unsigned restart_seed = 1;
  int threads = 2;  // threads of the intervals' Jacobians over the segments
};

// the friction's unknowns: coulomb_n [N], static_excess_n [N], viscous_n_s_per_m
// [N s/m] (PistonUnknowns' bounds and starts), bristle_stiffness_n_per_m [N/m] (the
// LuGre bristles' sigma0: a stiction stiffer than the profile's 1e6 N/m lets the piston
// move tens of um where it sticks, which the position shows)
std::vector<CalibrationUnknown> FrictionUnknowns(const pneumatics::ActuatorParams& base);
// the candidate: stribeck_velocity_m_per_s [m/s], 1..200 mm/s, from the profile's
std::vector<CalibrationUnknown> StribeckUnknown(const pneumatics::ActuatorParams& base);

struct FrictionFit {
  std::vector<CalibrationUnknown> unknowns;  // FrictionUnknowns (and the Stribeck velocity if on)
  std::vector<double> values;                // the estimates [their units]
  std::vector<double> std_error;             // cluster-robust (the sandwich)
  std::vector<double> std_error_white;       // under white residuals
  std::vector<bool> at_bound;
  std::vector<IntervalParts> interval;       // one per unknown
  IntervalParts static_interval;             // F_s = F_c + excess [N]
  double static_n = 0.0;                     // [N]
  double t_quantile = 1.96;                  // of the 95 % intervals [-]
  // the Stribeck velocity's decision (empty name when not tried)
  OptionalUnknown stribeck;
  // where the held Stribeck curve came from (ForceBalanceFriction's rule, as the report
  // says it; empty for the mechanical fit, which fits the velocity where it may)
  std::string stribeck_curve;
  double cost = 0.0;              // 0.5 sum of squared residuals, y over its noise [-]
  double noise_floor_cost = 0.0;  // what the position sensor's noise alone gives [-]
  double cost_ratio = 0.0;        // cost over it [-]
  double nrmse_y = 0.0;           // of the fitted rows [-]
  std::size_t segments = 0;       // fitted segments
  int iterations = 0;
  bool converged = false;
  pneumatics::ActuatorParams params;  // the base profile with the friction applied
};

// fits the friction to the position of a checked log with p1, p2, from `base`'s values;
// throws InputError for a log without pressures or too short for two segments
FrictionFit FitFrictionFromPressures(const LogSignals& log, const pneumatics::ActuatorParams& base,
                                     double mass_kg, const FrictionFitOptions& options = {});

// the piston over rows [begin, end) driven by the measured pressures (each row's
// interval in steps_per_period physics steps, the pressures linear between its two
// rows) from the measured position at `begin` with velocity v0 [m/s], the bristle at the
// force balance; writes y [m] at each row
void SimulatePistonFromPressures(const pneumatics::ActuatorParams& p, double mass_kg,
                                 const LogSignals& log, std::size_t begin, std::size_t end,
                                 int steps_per_period, double v0_m_per_s, double* y_m);

}  // namespace pneumarm::identify
