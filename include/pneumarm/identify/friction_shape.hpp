#pragma once
// Whether a log pins the viscous friction: the force balance on the measured pressures,
// profiled over the Stribeck curve's shape.
//
// On each row where the piston slides, a local quadratic in time (the log's actual
// stamps) through the measured position gives y' and y'', and through the chamber force
// A (p1 - p2) its smoothed value; the friction the row shows is
//   F_row = A (p1 - p2) - m_E y''.
// For each Stribeck exponent delta of a list, and the Stribeck velocity v_s on a
// logarithmic grid, the steady sliding friction
//   F(v) = sign(v) (F_c + (F_s - F_c) exp(-|v / v_s|^delta)) + C_f v
// is fitted to the rows by least squares in F_c, F_s - F_c and C_f, each non-negative
// (Ceres with bounds where the unconstrained solution has a negative one). The grid's
// shapes (delta, v_s) whose cost lies within the likelihood ratio's 95 % threshold of
// the best (chi-square, two degrees of freedom) are the ones the log cannot tell apart;
// the spread of C_f (and F_c) over them says whether the log pins it, whatever the fits
// that assume one shape report.
//
// Why: a log whose piston slides only up to a few Stribeck velocities lets the curve's
// shape trade with C_f. On the reference rig's 20 s logs under the 40 ms PRBS (speeds to
// 31-86 mm/s, the 99th percentile) C_f spread over as much as 97..517 N s/m (rig 1, truth
// 201) and no log was pinned; under 100 ms bits (126-325 mm/s) six of the eight were, each
// spread within -5..+13 % of the truth (docs/identify.md, "What pins the viscous
// friction").
//
// It is an equation-error formulation, independent of the output-error fits
// (identify/piston_fit, identify/friction_fit): no simulation, no bristle, no start
// states; it reads the sliding friction only (rows slower than min_speed_m_per_s, the
// presliding after each reversal and the stuck piston are left out), so it says nothing
// of the breakaway or the presliding.

#include <cstddef>
#include <string>
#include <vector>

#include "pneumarm/identify/friction_fit.hpp"
#include "pneumarm/identify/log_signals.hpp"
#include "pneumarm/pneumatics/pneumatic_actuator.hpp"

namespace pneumarm::identify {

struct FrictionShapeOptions {
  // rows of the local quadratic, odd (20 ms at 1.8 ms: short against the 40 ms PRBS
  // bit, long enough that y'' from 3 um of position noise is 0.06 m/s2 per row) [-]
  int window_rows = 11;
  // the rows used: sliding at least this fast [m/s] (below, the stuck piston and the
  // reversals, where the steady sliding law does not hold)
  double min_speed_m_per_s = 0.005;
  // and travelled at least this far since the last reversal [m]: the presliding, where
  // the friction builds up from the other direction's and the steady law does not hold,
  // left out. An assumption: 5 x the profile's presliding between -F_s and +F_s (2 x
  // 40 um, pneumatics/friction's bristle at 1e6 N/m); on the configured plant's 40 ms
  // PRBS log the rows within it had put C_f at 3 x the truth
  double min_travel_m = 0.4e-3;
  // the Stribeck exponents profiled (pneumarm's Gaussian is 2, the exponential curve 1)
  std::vector<double> exponents = {0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0};
  // the Stribeck velocity's grid, logarithmic [m/s]
  double min_stribeck_velocity_m_per_s = 0.002;
  double max_stribeck_velocity_m_per_s = 0.1;
  int stribeck_velocity_points = 41;
  // the residuals' correlation length in rows: the overlapping windows make about
  // rows / this independent rows (an assumption: the window's length) [-]; 0: window_rows
  double correlation_rows = 0.0;
  // the blocks of the best shape's cluster-robust standard errors: the sliding rows
  // within this much of the log's time (and within one piece) are one block, their
  // residuals free to correlate (the piston fit's 1 s segments) [s]
  double block_s = 1.0;
  // the profile's own Stribeck curve (pneumatics.friction's exponent and velocity),
  // fitted and tested against the best as the grid's shapes are (FrictionShapeProfile::
  // own_shape) where both are positive; 0: not [-], [m/s]
  double own_exponent = 0.0;
  double own_stribeck_velocity_m_per_s = 0.0;
  // C_f is pinned when its spread over the shapes the log cannot tell apart is at most
  // this share of their mid value (the 10 % either way) [-]
  double pinned_spread = 0.2;
};

// one Stribeck exponent's best fit over the v_s grid
struct FrictionShapeEntry {
  double exponent = 0.0;                   // delta [-]
  double stribeck_velocity_m_per_s = 0.0;  // v_s of the least cost [m/s]
  double coulomb_n = 0.0;                  // F_c [N]
  double static_excess_n = 0.0;            // F_s - F_c [N]
  double viscous_n_s_per_m = 0.0;          // C_f [N s/m]
  // (its best cost - the least cost) over the residual variance, per independent row:
  // the likelihood ratio's statistic [-]
  double cost_increase = 0.0;
  bool feasible = false;    // some v_s's normal equations were solved
  bool admissible = false;  // feasible and cost_increase within the 95 % threshold
};

struct FrictionShapeProfile {
  bool computed = false;
  std::string reason;       // why not, when not computed
  std::size_t rows = 0;     // the sliding rows used
  double residual_n = 0.0;  // the best fit's residual standard deviation [N]
  double threshold = 0.0;   // the 95 % threshold of cost_increase (chi-square, 2 dof) [-]
  double correlation_rows = 0.0;
  double speed_p50_m_per_s = 0.0;          // the sliding rows' median |y'| [m/s]
  double speed_p99_m_per_s = 0.0;          // and their 99th percentile [m/s]
  std::vector<FrictionShapeEntry> shapes;  // one per exponent, in the options' order
  std::size_t best = 0;                    // the least cost's index in shapes
  // C_f and F_c over the grid's admissible shapes (every v_s, not only each exponent's
  // best) [N s/m], [N]
  double viscous_low_n_s_per_m = 0.0, viscous_high_n_s_per_m = 0.0;
  double coulomb_low_n = 0.0, coulomb_high_n = 0.0;
  bool viscous_pinned = false;  // the spread of C_f within options.pinned_spread
  // the fit at options' own curve (not feasible where none was given)
  FrictionShapeEntry own_shape;
  // the best shape's F_c, F_s - F_c and C_f standard errors with that shape held:
  // cluster-robust (the sandwich over blocks of options.block_s; a coefficient on its
  // bound of 0 keeps the unconstrained one's) [N], [N], [N s/m]
  double coulomb_std_error_n = 0.0;
  double static_excess_std_error_n = 0.0;
  double viscous_std_error_n_s_per_m = 0.0;
};

// the default options with `base`'s own Stribeck curve to test (own_exponent,
// own_stribeck_velocity_m_per_s)
FrictionShapeOptions FrictionShapeOptionsOf(const pneumatics::ActuatorParams& base);

// the profile of a checked log with p1, p2 and the piston's equivalent mass [kg] and
// area [m2]; a log without pressures, or with fewer than 200 sliding rows, gives
// computed = false and the reason (a log the fits accept must not be refused here)
FrictionShapeProfile ProfileFrictionShape(const LogSignals& log, double mass_kg, double area_m2,
                                          const FrictionShapeOptions& options = {});

// the friction a computed profile gives, as the piston fit holds it
// (PistonFitOptions::FrictionSource::kForceBalance): `base` with F_c and C_f held, and
// the Stribeck curve
// - the base's own where the profile fitted it (options' own_exponent and
//   own_stribeck_velocity_m_per_s, the base's) and found it admissible: F_c and C_f its
//   fit's, the excess the base's (the profile's assumption stands where the log does not
//   contradict it);
// - else the best shape's with its excess, where the sliding rows see that excess (beyond
//   2 standard errors);
// - else the base's curve and excess with the best shape's F_c and C_f.
// The estimates F_c and C_f (PistonUnknowns' definitions; F_c raised to its lower bound,
// and flagged there, where the fit has less): each interval's robust part the best
// shape's standard error and its mismatch part ("stribeck_shapes") the farther end of its
// spread over the admissible shapes over 1.96, so that the 95 % interval holds that
// spread. F_s - F_c is not among them: the force balance leaves out the breakaway, which
// the chain's fit sees (it fits the excess)
FrictionFit ForceBalanceFriction(const FrictionShapeProfile& profile,
                                 const pneumatics::ActuatorParams& base);

// the advice for a profile that does not pin C_f: what a log that pins it has, in one
// sentence; empty when pinned or not computed
std::string FrictionShapeAdvice(const FrictionShapeProfile& profile);

}  // namespace pneumarm::identify
