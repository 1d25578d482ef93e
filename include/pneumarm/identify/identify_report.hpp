#pragma once
// What `pneumarm identify` reports from a log: the eq. 4 model with its standard
// errors, what eq. 5 says it means (m_E, k_q, C_f), the fit and validation NRMSE, the
// PVA gains (eq. 12) at the identified model, and a robot profile fragment whose
// comments record the log, the method and the fit. Text, JSON, YAML and a gnuplot
// figure of measured against predicted position.

#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/control/pole_placement.hpp"
#include "pneumarm/identify/friction_shape.hpp"
#include "pneumarm/identify/linear_fit.hpp"
#include "pneumarm/identify/log_signals.hpp"
#include "pneumarm/spec/robot_profile.hpp"
#include "pneumarm/identify/piston_fit.hpp"

namespace pneumarm::identify {

// a validation NRMSE above this is reported as a poor fit [-]
inline constexpr double kPoorFitNrmse = 0.3;
// the linear model does not describe a log whose command sits inside the valve's dead
// zone in more than this share of the fitted rows [-] (eq. 4 has no dead zone: its b0
// then averages the closed and the open valve; an assumption of this project)
inline constexpr double kMaxDeadZoneShare = 0.2;

struct IdentifyReport {
  std::filesystem::path log_file;
  std::filesystem::path profile_file;  // where A, V, P0, r, R, T came from
  std::size_t rows = 0;
  double period_s = 0.0;
  double duration_s = 0.0;
  LogTiming timing;  // the log's time base: jitter, gaps
  LinearFit linear;
  // the fit ran on UniformLog(log): the log's longest piece resampled (the log had
  // jittered time stamps or gaps); predicted_y_m follows that log's rows
  bool resampled = false;
  // the share of the fitted rows whose command lies inside the valve's dead zone (the
  // --robot profile's overlap per side, in volts of max_command_v) [-]; NaN: not known
  double dead_zone_share = std::numeric_limits<double>::quiet_NaN();
  control::PlantModelParams eq5_params;  // the profile's, as eq. 5 reads them
  ImpliedParameters implied;
  control::PoleSpec poles;     // the paper's design specification
  control::PvaGains gains;     // eq. 12 at the identified model
};

// fits the linear model to a checked log and fills the report
IdentifyReport IdentifyLinear(const LogSignals& log, const control::PlantModelParams& eq5_params,
                              const std::filesystem::path& profile_file,
                              const LinearFitOptions& options = {});

// the share of rows [0, rows) of `log` whose command lies inside `valve`'s dead zone
// (u within its null offset plus the overlap of the side it points to) [-]
double DeadZoneShare(const LogSignals& log, const pneumatics::ValveParams& valve,
                     std::size_t rows);

// whether the linear model describes the log: validation NRMSE at most kPoorFitNrmse
// and (when known) the dead-zone share at most kMaxDeadZoneShare
bool LinearDescribesLog(const IdentifyReport& r);

// the report as JSON (SI units, keys named with them); `describes_log`,
// `dead_zone_share` and `validation_nrmse_limit` say whether the model fits the log
nlohmann::ordered_json ReportJson(const IdentifyReport& r);

// the report as text for a terminal
std::string ReportText(const IdentifyReport& r);

// a robot profile fragment (YAML): pneumatics.valve.flow_gain_kg_per_s_v and
// pneumatics.friction.viscous_n_s_per_m as eq. 5 implies them, with comments
std::string RobotFragment(const IdentifyReport& r);

// measured y, the model's y (fit and validation parts) and u over time, as a PNG;
// `log` is the one fitted (UniformLog of the log read)
void WriteFitFigure(const std::filesystem::path& png, const LogSignals& log,
                    const IdentifyReport& r);

// what `pneumarm identify --model piston` reports: the piston model's estimates with
// their intervals, the fit, and what the controller is designed with on the result
struct PistonReport {
  std::filesystem::path log_file;
  std::filesystem::path profile_file;  // the base profile (everything not fitted, the starts)
  std::size_t rows = 0;
  double period_s = 0.0;
  double duration_s = 0.0;
  LogTiming timing;  // the log's time base: jitter, gaps (the fit runs on the actual times)
  PistonFit fit;
  // whether the log pins C_f whatever the Stribeck curve's shape: the force balance on
  // the measured pressures (identify/friction_shape), beside the fit
  FrictionShapeProfile friction_shape_profile;
  // eq. 5's k_q of the fitted valve: the mean supply/exhaust edge gain just outside the
  // dead zone at P0 (iso6358), or its linear gain [kg/(s V)]
  double design_flow_gain_kg_per_s_v = 0.0;
  double dead_zone_estimate_v = 0.0;  // the driver's inverse: the two sides' mean [V]
  control::LinearModel design_model;  // eq. 5 at the fitted values and the log's mass
  control::PoleSpec poles;            // the paper's design specification
  control::PvaGains gains;            // eq. 12 at design_model
};

// fits the piston model to a checked log and fills the report
PistonReport IdentifyPiston(const LogSignals& log, const pneumatics::ActuatorParams& base,
                            const std::filesystem::path& profile_file, double mass_kg,
                            const PistonFitOptions& options = {});

// the report as JSON (SI units, 95 % intervals beside each estimate)
nlohmann::ordered_json PistonReportJson(const PistonReport& r);

// the report as text for a terminal
std::string PistonReportText(const PistonReport& r);

// which model `--model both` recommends: "linear" when it describes the log
// (LinearDescribesLog) and the piston model does not predict the held-out y better by
// more than a factor of 2, else "piston"; and why, in one sentence
struct ModelChoice {
  std::string model;
  std::string reason;
};
ModelChoice ChooseModel(const IdentifyReport& linear, const PistonReport& piston);

// a whole robot profile, written by the one writer (spec/robot_profile.hpp): `base` (the
// --robot profile) with the estimates (each changed key marked with its nominal value)
// and a `controller_design:` section (the eq. 5 k_q and C_f and the dead-zone estimate
// the PVA controllers are then designed with); first line the fragment marker, then
// comments recording the log, method and fit; throws InputError if the base already
// has a controller_design
std::string PistonProfileText(const PistonReport& r, const spec::RobotProfile& base);

// measured against predicted y and chamber pressures (fit and validation segments), u
void WritePistonFitFigure(const std::filesystem::path& png, const LogSignals& log,
                          const PistonReport& r);

// what an engineer reads the fit by, `png` in its folder (gnuplot): three zoom windows
// at the largest reversals of the command (y measured and predicted, u: the delay and
// the dead zone visible), the residuals of y and of each pressure over the log with
// the segments' restarts marked, the delay's cost curve with the estimate and its
// interval, and each estimate's 95 % interval relative to its value
void WritePistonDiagnostics(const std::filesystem::path& png, const LogSignals& log,
                            const PistonReport& r);

}  // namespace pneumarm::identify
