#pragma once
// The nonlinear parameters of joint 1's actuator from a log: the valve's flow gain (a
// scale of every conductance of the profile), its dead zone on each side, the piston's
// Coulomb, static and viscous friction, and the loop delay. The log's valve command u
// drives a simulation of the piston built from the project's own pneumatic model
// (pneumatics::Advance for valve, chambers and friction state, PistonForce_n on a rigid
// piston of the equivalent mass m_E, semi-implicit Euler as MuJoCo steps it), and the
// unknowns are fitted by bounded nonlinear least squares (Ceres, numeric derivatives, the
// segments' start parameters eliminated by the Schur complement) to
// the measured position and chamber pressures.
//
// The piston is an integrator: simulated from u alone over tens of seconds it drifts
// away from any log. The log is therefore cut into segments (1 s by default, never
// across a gap of the log's time: LogPieces), each simulated from the state measured
// at its start (y; p1, p2 with a correction fitted per segment, since a pressure error
// of a few 100 Pa drifts a free piston by mm in a second; the spool at its command;
// the bristle at the force balance; the start velocity fitted per segment), a
// multiple-shooting output-error fit on the log's own time stamps (each row's interval
// in steps_per_period physics steps). The held-out segments start from the measured
// state alone. The loop delay is continuous (control::LoopDelay, the command's mean
// over each physics step): profiled first (whole periods, then half periods; each
// delay tried with the unknowns fitted at it on a few segments, since the cost has
// local minima in it), then fitted with the other unknowns on all segments from the
// best. Bristle stiffness and damping, the Stribeck velocity, the chambers, the
// cylinder and the spool dynamics stay at the profile's values.
//
// The intervals are cluster-robust (a sandwich estimator over the segments): the
// Gauss-Newton information H = sum_s H_s (each segment's start parameters eliminated
// by its Schur complement) and the scores g_s = J_s' r_s per segment give
// cov = G/(G-1) H^-1 (sum_s g_s g_s') H^-1 over the G fitted segments, a Student t
// quantile with G - 1 degrees of freedom. Residuals correlated within a segment
// (every model error is) and a model that does not describe the log enter the scores;
// the white-noise covariance, sigma^2 H^-1, is reported beside it. Both come from
// per-segment Jacobians: memory linear in the log's length. The 95 % intervals
// (PistonFit::interval) add to the robust part (the larger of that sandwich and the
// delete-one-segment jackknife) a model-mismatch part in quadrature: how far the
// one-step estimates of two parts of the data (split by channel, speed, command,
// direction, time) lie from the fit beyond their noise (identify/fit_uncertainty).

#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "pneumarm/identify/calibration.hpp"
#include "pneumarm/identify/fit_uncertainty.hpp"
#include "pneumarm/identify/log_signals.hpp"
#include "pneumarm/identify/piston_structure.hpp"
#include "pneumarm/pneumatics/pneumatic_actuator.hpp"

namespace pneumarm::identify {

// the unknowns always fitted, in the order of PistonUnknowns(); a fit's own list
// (PistonFit::unknowns) follows them with the optional ones it switched on
inline constexpr int kPistonUnknowns = 6;

// flow_gain_scale (every valve conductance and k_q times this, relative to the profile
// [-]), dead_zone_positive_fraction, dead_zone_negative_fraction [-], coulomb_n [N],
// static_excess_n (F_s - F_c [N]), viscous_n_s_per_m [N s/m], with physical bounds;
// starts at the base profile's values
std::vector<CalibrationUnknown> PistonUnknowns(const pneumatics::ActuatorParams& base);

// the unknowns fitted only where the log supports them, starting at (and judged against)
// the base profile's values: exhaust_edge_ratio (pneumatics.valve.exhaust_edge_ratio
// [-]), null_offset_v [V], polytropic_exponent (pneumatics.thermodynamics' [-]),
// subsonic_index and critical_pressure_ratio (pneumatics.valve's ISO 6358 m and b [-]),
// leak_supply_scale and leak_exhaust_scale (pneumatics.valve.leak_conductance_*_m3_per_s_pa
// over the profile's, both as a share of the supply edge: on top of flow_gain_scale [-])
// stribeck_velocity_m_per_s [m/s] and stribeck_exponent [-] (pneumatics.friction's; tried
// after the structure step where PistonFitOptions::friction_shape asks)
std::vector<CalibrationUnknown> PistonOptionalUnknowns(const pneumatics::ActuatorParams& base);

// PistonFit::friction_from where kForceBalance held the force balance's friction
inline constexpr const char kFrictionForceBalance[] = "force-balance";
// where kForceBalance found the log does not pin C_f (or the force balance had too few
// sliding rows) and the chain fitted the friction
inline constexpr const char kFrictionChainNotPinned[] =
    "chain (the force balance does not pin C_f)";
// and where the profile's friction is viscous alone (pneumatics.friction.model viscous):
// the force balance's law has the dry friction such a profile lacks
inline constexpr const char kFrictionChainViscous[] =
    "chain (the profile's friction is viscous alone)";

struct PistonFitOptions;
// those of PistonOptionalUnknowns that `options` tries (none without optional_unknowns),
// in a round (CandidateRound): kWithTheOthers, from the fit in the profile's structure
// (the exhaust ratio, and those named by --optional: the null offset, the exponent, m
// and b, the leaks on every log); kAfterStructure, from the fit in the structure kept,
// only where its cost over the noise floor `cost_ratio` exceeds
// options.restart_cost_ratio (the subsonic index's kAuto, the leaks' kWhereMismatched,
// the Stribeck curve's shape where friction_shape asks and `chain_friction` says the fit
// holds the chain's friction: F_c fitted, not held at the mechanical fit's,
// PistonFitOptions::friction_from)
enum class CandidateRound { kWithTheOthers, kAfterStructure };
std::vector<CalibrationUnknown> PistonCandidates(
    const pneumatics::ActuatorParams& base, const PistonFitOptions& options,
    double cost_ratio = 0.0, CandidateRound round = CandidateRound::kWithTheOthers,
    bool chain_friction = true);

// an optional unknown, fitted with the others, and whether the log supports it
struct OptionalUnknown {
  std::string name;
  std::string unit;
  double default_value = 0.0;  // the base profile's value, kept when not switched on
  double value = 0.0;          // its estimate with every candidate free [its unit]
  double std_error = 0.0;      // cluster-robust
  double ci95_low = 0.0;       // the 95 % interval (Student t)
  double ci95_high = 0.0;
  bool at_bound = false;
  bool switched_on = false;  // the interval excludes default_value: kept in the fit
  std::string reason;
};

struct PistonFitOptions {
  double validation_fraction = 0.25;  // last part of the log kept out of the fit [-]
  double segment_s = 1.0;             // length of each simulated segment [s]
  int steps_per_period = 4;           // physics steps per sample (the run's 0.45 ms at 1.8 ms)
  // pneumatic sub-steps per physics step in the fit's simulation (0: the profile's);
  // 1 halves the fit's cost, but on the configured plant's log it moves F_c from 24.4
  // to 30.5 N (truth 25): the profile's sub-steps are the default
  int substeps = 0;
  double max_delay_s = 0.015;  // loop delays 0..this are profiled [s] (the calibration's
                               // bound: A/D, computation, D/A and the sensor's latency)
  int max_iterations = 40;     // Levenberg-Marquardt iterations of the final fit
  // the final fit stops when an iteration lowers the cost by less than this share [-]
  // (1e-7 took 26 iterations on a 60 s log where 1e-5 takes 6: the last 20 moved the
  // estimates by less than a third of their standard errors; on BM_IdentifyPiston/60
  // 1e-4 takes 10 where 1e-5 took 15, and the 5 moved every estimate by less than 0.02
  // of its standard error, docs/identify.md "Cost")
  double function_tolerance = 1e-4;
  // segments, spread over the fitted part, of the coarse fits that profile the delay
  // (each delay tried is fitted on these; the final fit at the best uses all)
  int coarse_segments = 6;
  // Levenberg-Marquardt iterations of each of those fits, each from the previous delay's
  // fit: they rank the delays (BM_IdentifyPiston/60: from 3.6 to 7.2 ms each delay's cost
  // after 2 iterations within 0.8 % of its cost after 5, neighbouring delays' 3-15 x
  // apart; on reference rig 2 of seed 1, whose delays' costs lie within 1 %, the same
  // delay chosen and every estimate within 0.05 of its standard error)
  int profile_screen_iterations = 2;
  // and of the best delay's fit, continued at its delay from its ranking fit: the final
  // fit's start
  int profile_iterations = 5;
  int threads = 2;             // threads of the intervals' Jacobians over the segments (the solve runs on one, for reproducible estimates)
  // restarts when the fit's cost exceeds restart_cost_ratio times the noise floor (the
  // cost the sensors' noise alone gives, PistonFit::noise_floor_cost): a local minimum,
  // or a model that does not describe the log; each restart profiles and fits again
  // from seeded starts spread about the profile's, the least cost is kept
  int restarts = 3;
  double restart_cost_ratio = 3.0;  // [-]
  // after the fit, PistonOptionalUnknowns freed with the rest (one more final fit from
  // it), each kept where its 95 % interval excludes the profile's value; false: the six
  bool optional_unknowns = true;
  // the null offset among them: off by default, since on a log of the reference rig
  // moved next to this model class (no offset in it) it was switched on at -0.015 V
  // and moved the P->A dead zone 6.5 % off (nearly degenerate with the two dead zones;
  // docs/identify.md)
  bool optional_null_offset = false;
  // the chambers' polytropic exponent among them (with the polytropic model only): off
  // by default; on the reference rig it absorbs the chambers' energy balance (above 1.4,
  // docs/identify.md, "The reference rig")
  bool optional_polytropic_exponent = false;
  // the flow law's subsonic index m (ISO 6358-1:2013, pneumatics.valve.subsonic_index;
  // the ISO 6358 flow model only) among them: kAuto tries it after the others and the
  // structure step, in the structure kept, where that fit does not describe the log (its
  // cost above restart_cost_ratio x the noise floor, the structure step's gate), so the
  // model class's logs and the
  // configured plant's fit are unchanged; kOn with the others (`--optional
  // subsonic_index`), kOff never.
  // On the reference rig's logs (m 0.45-0.6) it is tried on all eight (docs/identify.md,
  // "The flow law's subsonic index")
  enum class Tried { kOff, kAuto, kOn };
  Tried optional_subsonic_index = Tried::kAuto;
  // the critical pressure ratio b among them (the ISO 6358 model only): off by default,
  // `--optional critical_pressure_ratio` (docs/identify.md: beside m on these logs)
  bool optional_critical_ratio = false;
  // the valve's two leak conductances among them (leak_supply_scale, leak_exhaust_scale;
  // the ISO 6358 valve's, from a profile's leaks above 0): tried with the subsonic index
  // after the structure step, where the fit in the structure kept stays above
  // restart_cost_ratio x the noise floor (kWhereMismatched; tried with the other
  // candidates before the structure step instead, on reference rig 0 they took the flow
  // law's share of the misfit, 1.58 / 1.47 x where the rig has 1.1, and its C_f went +4.4
  // -> +16 %; after it, 1.14 / 1.10 and +4.3 %: docs/identify.md, "The leaks fitted"; as
  // the structure step: at the floor the leaks have no misfit to take, and the model
  // class's logs and the configured plant's keep their fit to the bit), on every log
  // (kAlways: --optional names them), or never. The leaks' ratio sets where the centred
  // valve holds the chambers (their pressures at rest and through the dead zone), which
  // the fit could otherwise mend only with the exhaust edges' ratio or the friction
  // (docs/identify.md, "The leaks fitted")
  enum class Leaks { kNever, kWhereMismatched, kAlways };
  Leaks optional_leaks = Leaks::kWhereMismatched;
  // after the structure step, where the fit still does not describe the log (its cost
  // above restart_cost_ratio x the noise floor) and its friction is the chain's: the
  // Stribeck curve's velocity and exponent (pneumatics.friction.stribeck_velocity_m_per_s,
  // stribeck_exponent; PistonOptionalUnknowns) freed with the subsonic index and the
  // leaks (CandidateRound::kAfterStructure), each switched on where its 95 % interval
  // excludes the profile's; at the floor nothing is tried. Off by default: on the reference rig's eight 20 s logs the exponent was
  // identified on none and v_s switched on on one (rig 3: its interval missing the truth,
  // F_c -95 %, C_f +255 %), and the rig's own curve given by hand moved C_f toward the
  // truth on one rig and away on two (docs/identify.md, "The Stribeck curve's shape from
  // the log"); the held-constants part counts both instead
  bool friction_shape = false;
  unsigned restart_seed = 1;        // the starts' random stream
  // after the fit (and its optional unknowns), where its cost exceeds restart_cost_ratio
  // x the noise floor, the model's other structures tried, each one trial fit from its
  // end, and one kept where the log supports it (identify/piston_structure: the gas
  // polytropic or the energy balance, the spool first or second order with its bandwidth
  // fitted; docs/identify.md, "The model's structure"). On by default: on the reference
  // rig's eight logs it kept the energy balance on all, the cost 2-5 x lower; on the
  // model class's logs (at the floor) it tries nothing
  bool structure = true;
  // where the friction (F_c, F_s - F_c, C_f) comes from: kChain, fitted with the rest
  // by the whole chain (valve -> chambers -> force -> piston); kPressures, the
  // mechanical fit driven by the measured pressures (identify/friction_fit) and held at
  // its estimates (with its intervals) while the chain fits the valve and the delay;
  // kPressuresStart, the chain fit of all six started from the mechanical estimates;
  // kAuto, the chain's where its fit (after its restarts) describes the log (cost at most
  // restart_cost_ratio x the noise floor), else kPressures: a chain that does not
  // describe the log makes its friction, the cheapest knob for a force error of the
  // simulated pressures, absorb the mismatch (docs/identify.md, "The friction from the
  // measured pressures"); kForceBalance, where the force balance on the measured
  // pressures pins C_f (identify/friction_shape's profile) and the profile has a dry
  // friction (lugre or stribeck), F_c, C_f and a Stribeck curve held at the force
  // balance's (ForceBalanceFriction: which curve, the intervals) while the chain fits
  // the valve, the breakaway's excess and the delay, elsewhere kChain (docs/identify.md,
  // "The friction from the force balance")
  enum class FrictionSource { kChain, kPressures, kPressuresStart, kAuto, kForceBalance };
  // kForceBalance by default: on the reference rig's eight 100 ms logs it put F_c within
  // 1.9 % and C_f within 1.4 % on the six it pins (kChain: 10.7 % and 7.7 %), the intervals
  // 84 / 91 (kChain 84 / 92); on the model class's 40 rigs under 100 ms bits 264 / 280
  // (kChain 265 / 280); a log it does not pin (the 40 ms PRBS's) gets kChain's fit
  // (docs/identify.md, "The friction from the force balance")
  FrictionSource friction_from = FrictionSource::kForceBalance;
  // the energy model's chambers: each segment's temperatures from a run-in over this
  // much of the log before its first row (SimulatePistonSegment) [s]; 0: at the
  // supply's temperature. The gas's wall heat exchange relaxes over about a second
  // (m c_v / (h A_wall) = 0.9 s for a chamber at mid-stroke, 4 bar, 30 W/(m2 K)); on an
  // 8 s log of the simulator's energy plant 1 s ran in as far as 3 s did
  // (docs/identify.md, "The energy model's start state")
  double energy_run_in_s = 1.0;
};

// one fitted segment's start, against the measured state
struct SegmentStart {
  std::size_t begin = 0;        // its first row
  double t_s = 0.0;             // the row's time [s]
  double velocity_m_per_s = 0.0;  // the fitted start velocity [m/s]
  double pa_shift_pa = 0.0;     // the fitted start pressures minus the measured [Pa]
  double pb_shift_pa = 0.0;
  bool mismatch = false;        // a shift above kStartShiftNoiseMultiple x the noise
};
// a start pressure shifted by more than this many standard deviations of the pressure
// sensors' noise is flagged: the shift absorbs what the model does not describe
inline constexpr double kStartShiftNoiseMultiple = 3.0;
// the share of flagged segments above which the fit as a whole is flagged [-]
inline constexpr double kStartMismatchShare = 0.1;

// the fitted actuator and how well it predicts
struct PistonFit {
  // names, units, bounds, starts: PistonUnknowns, then the optional ones switched on
  std::vector<CalibrationUnknown> unknowns;
  std::vector<double> values;                       // the estimates [their units]
  // one standard error each, cluster-robust (the sandwich over segments)
  std::vector<double> std_error;
  // (the intervals use IntervalParts::total, which holds this and the mismatch part)
  // one standard error each under white residuals (sigma^2 H^-1), for comparison
  std::vector<double> std_error_white;
  std::vector<bool> at_bound;                       // the estimate sits on a bound
  // each unknown's interval and its parts, then the loop delay's (the last)
  std::vector<IntervalParts> interval;
  // the cluster-robust (sandwich) correlations of the unknowns and the loop delay (the
  // last), row by row; 0 off the diagonal of one on a bound (held there)
  std::vector<std::vector<double>> correlation;
  IntervalParts static_interval;  // F_s's, with the covariance of F_c and F_s - F_c [N]
  // every optional unknown tried, and whether it was switched on (empty when
  // PistonFitOptions::optional_unknowns is false)
  std::vector<OptionalUnknown> optional;
  // the white-noise BIC of the fit with every optional unknown against the fit without:
  // below 0 it prefers them (reported only: it counts correlated residuals as independent)
  double optional_delta_bic_white = 0.0;
  // the structures tried and the one kept (tried false unless PistonFitOptions::structure);
  // `params` and `unknowns` are the kept structure's
  StructureChoice structure;
  double cost = 0.0;           // the final cost, 0.5 sum of squared weighted residuals [-]
  std::size_t residuals = 0;   // the weighted residuals fitted
  double t_quantile = 1.96;  // the 97.5 % Student t quantile the 95 % intervals use [-]
  double static_n = 0.0;                            // F_s = F_c + excess [N]
  double static_std_error_n = 0.0;      // its standard error, with the covariance of the two [N]
  double delay_s = 0.0;                 // the loop delay, continuous [s]
  double delay_std_error_s = 0.0;       // its standard error, cluster-robust [s]
  double delay_std_error_white_s = 0.0;  // under white residuals [s]
  bool delay_at_bound = false;          // at 0 or at max_delay_s
  int delay_steps = 0;                  // the delay rounded to physics steps (reports only)
  double mass_kg = 0.0;                 // the equivalent mass the piston was simulated with
  pneumatics::ActuatorParams params;    // the base profile with the estimates applied
  std::vector<double> predicted_y_m;    // the model's y over the whole log, segment by segment [m]
  std::vector<double> predicted_pa_pa;  // chamber A [Pa]
  std::vector<double> predicted_pb_pa;  // chamber B [Pa]
  std::size_t fit_samples = 0;          // rows [0, fit_samples) were fitted
  std::size_t segment_samples = 0;      // rows per segment (at most)
  // every segment simulated, fitted then held out: [first row, end row)
  std::vector<std::pair<std::size_t, std::size_t>> segments;
  std::size_t fitted_segments = 0;      // the first this many of `segments` were fitted
  std::vector<SegmentStart> starts;     // the fitted segments' starts
  double pressure_noise_pa = 0.0;       // the pressure sensors' noise, from the log [Pa]
  std::size_t mismatched_starts = 0;    // starts flagged
  bool start_mismatch = false;          // more than kStartMismatchShare of them flagged
  double nrmse_y_fit = 0.0;             // |y - y_model| / |y - mean y|, fitted rows [-]
  double nrmse_y_validation = 0.0;      // the same over the held-out rows [-]
  double nrmse_p_validation = 0.0;      // both pressures pooled, held-out rows [-]
  double residual_std = 0.0;            // of the weighted residuals [-]
  int iterations = 0;                   // Levenberg-Marquardt iterations, all fits summed
  int delays_tried = 0;                 // delays fitted on the coarse segments
  // the coarse fit's cost at each delay tried, by delay (the delay's cost curve)
  std::vector<std::pair<double, double>> delay_profile;  // (delay [s], cost [-])
  // the final fit converged: its solver's tolerance reached and the Gauss-Newton step
  // from its end at most kConvergedStepLength standard errors long
  bool converged = false;
  // that step's length at the end, in white standard errors (identify/fit_uncertainty,
  // GaussNewtonStepLength) [-], and the Gauss-Newton steps taken from a final fit's end
  // where it was not yet its minimum (at most 3 a stage; the stages' summed: the first
  // fit's, the optional unknowns' trial fit's and the fit of those switched on)
  double final_step_length = 0.0;
  int continuations = 0;
  // the cost the sensors' noise alone gives on the fitted rows (the noise of y and of
  // the pressures estimated from the log, NoiseStd) [-], the final cost over it [-]
  // (about 1 for a model that describes the log) and that of the first fit, before any
  // restart
  double noise_floor_cost = 0.0;
  double cost_ratio = 0.0;
  double cost_ratio_first = 0.0;
  // the final cost still above restart_cost_ratio x the noise floor: the model does not
  // describe the log (or every start found a local minimum), the intervals do not hold
  bool cost_mismatch = false;
  int restarts = 0;      // restarts tried
  int restart_kept = 0;  // the restart kept (0: the first fit)
  // the minima the first fit and its restarts ended in, in the order tried (the first
  // fit alone where it needed no restart): each one's cost and estimates
  struct Minimum {
    double cost = 0.0;           // [-], as `cost`
    std::vector<double> values;  // the unknowns of the first stage (PistonUnknowns) [their units]
    double delay_s = 0.0;        // [s]
  };
  std::vector<Minimum> minima;
  // the cost difference within the noise (MinimaCostTolerance of the noise floor's
  // variance per residual, 2 noise_floor_cost / residuals) [-], the minima within it of
  // the least (the least included) and the least gap above it of one outside, over the
  // tolerance (infinity: none outside) [-]
  double minima_tolerance = 0.0;
  int minima_within = 0;
  double minima_nearest_outside = 0.0;
  // the constants the fit held, each with the spread its held-constants part counts
  // (identify/held_constants): its key under pneumatics., unit, held value, stated range
  // about it, standard deviation and the range's source [the constant's unit]
  struct HeldSpread {
    std::string key;
    std::string unit;
    double value = 0.0;
    double lower = 0.0;
    double upper = 0.0;
    double std_dev = 0.0;
    std::string source;
    // what the log says of it (fit_uncertainty, EstimateHeldParts): its one-step estimate
    // and standard deviation from the log alone (infinity: not seen), and the two
    // combined, the mean clipped into the range: what the held part counts
    double log_value = 0.0;
    double log_std_dev = 0.0;
    double combined_value = 0.0;
    double combined_std_dev = 0.0;
  };
  std::vector<HeldSpread> held_constants;
  // where the friction came from (PistonFitOptions::friction_from: "chain", "pressures",
  // "pressures-start", kFrictionForceBalance or, chosen by kAuto, "pressures (auto)", by
  // kForceBalance, kFrictionChainNotPinned or kFrictionChainViscous) and, for the
  // mechanical fit's, its cost over its noise floor, its NRMSE of y and its segments
  std::string friction_from = "chain";
  double friction_cost_ratio = 0.0;
  double friction_nrmse_y = 0.0;
  std::size_t friction_segments = 0;
  // with kFrictionForceBalance: where the Stribeck curve the fit held came from
  // (FrictionFit::stribeck_curve)
  std::string friction_curve;
};

struct FrictionShapeProfile;
// fits the unknowns to a log checked by CheckLogSignals that has the chamber pressures;
// `base` gives everything not fitted and the starts, `mass_kg` the equivalent mass;
// `profile`, where given, is the force balance's of this log (ProfileFrictionShape with
// FrictionShapeOptionsOf(base) at mass_kg: what kForceBalance reads), else computed
// where needed; throws InputError for a log without pressures or too short for the
// segments
PistonFit FitPistonModel(const LogSignals& log, const pneumatics::ActuatorParams& base,
                         double mass_kg, const PistonFitOptions& options = {},
                         const FrictionShapeProfile* profile = nullptr);

// how a profile predicts another log: the log cut into segments of options.segment_s
// (none across a gap), each simulated from its measured state (the velocity from a
// local slope, no fitted correction), u reaching the valve the profile's loop delay late
struct PistonPrediction {
  double nrmse_y = 0.0;     // |y - y_model| / |y - mean y| over the segments' rows [-]
  double nrmse_p = 0.0;     // both pressures pooled [-]
  std::size_t segments = 0;
};
PistonPrediction PredictPistonLog(const LogSignals& log, const pneumatics::ActuatorParams& p,
                                  double mass_kg, const PistonFitOptions& options = {});

// the equivalent mass a log was made at: the mean of its mE_steiner column [kg];
// throws OptionError (option "mass_kg", the mass a caller gives instead) naming the file
// when the log has none
double LogMass_kg(const LogSignals& log);

// what the piston's fits share (this one and identify/friction_fit):
// [begin, end) cut into segments of `length` rows within each piece of the log (none
// across a gap, LogPieces; pieces shorter than 10 rows left out), a short tail joined to
// the piece's last segment
std::vector<std::pair<std::size_t, std::size_t>> Segments(const LogSignals& log, std::size_t begin,
                                                          std::size_t end, std::size_t length);
// the element at index n / 2 of the sorted values; 0 for none
double UpperMedian(std::vector<double> v);
// the noise of a sampled signal: the median absolute second difference as a standard
// deviation (the signal's curvature adds to it) [the signal's unit]
double NoiseStd(const std::vector<double>& v);
// the pressure sensors' noise, the lesser of the two chambers' NoiseStd [Pa]
double PressureNoise_pa(const LogSignals& log);
// the velocity at row k: the slope of a least-squares line through rows k-5..k+5 [m/s]
double VelocityAt(const LogSignals& log, std::size_t k);

// the simulated piston over rows [begin, end) of `log` started from the measured state
// at `begin` with velocity v0 [m/s] and the measured pressures plus the corrections
// [Pa], each row's interval in `steps_per_period` physics steps, u reaching the valve
// `delay_s` late (control::LoopDelay; before the log's first row its first command);
// writes y [m], p_a, p_b [Pa] at each row (the state at the row's time). The chambers'
// temperatures at `begin`: the polytropic model's follow the pressures; the energy
// model's are the supply's after a run-in over `run_in_s` [s] of the log before
// `begin` (within its piece; none at its start or for run_in_s 0): the chambers' energy
// balance driven by the log's command (through the same delay) and measured positions,
// the pressures held to the measured ones at each row, one physics step per row
void SimulatePistonSegment(const pneumatics::ActuatorParams& p, double mass_kg,
                           const LogSignals& log, std::size_t begin, std::size_t end,
                           int steps_per_period, double delay_s, double v0_m_per_s, double* y_m,
                           double* pa_pa, double* pb_pa, double pa_correction_pa = 0.0,
                           double pb_correction_pa = 0.0, double run_in_s = 0.0);

}  // namespace pneumarm::identify
