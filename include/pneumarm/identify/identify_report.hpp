#pragma once
// What `pneumarm identify` reports from a log: the eq. 4 model with its standard
// errors, what eq. 5 says it means (m_E, k_q, C_f), the fit and validation NRMSE, the
// PVA gains (eq. 12) at the identified model, and a robot profile fragment whose
// comments record the log, the method and the fit. Text, JSON, YAML and a gnuplot
// figure of measured against predicted position.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/control/pole_placement.hpp"
#include "pneumarm/identify/linear_fit.hpp"
#include "pneumarm/identify/log_signals.hpp"

namespace pneumarm::identify {

// a validation NRMSE above this is reported as a poor fit [-]
inline constexpr double kPoorFitNrmse = 0.3;

struct IdentifyReport {
  std::filesystem::path log_file;
  std::filesystem::path profile_file;  // where A, V, P0, r, R, T came from
  std::size_t rows = 0;
  double period_s = 0.0;
  double duration_s = 0.0;
  LinearFit linear;
  control::PlantModelParams eq5_params;  // the profile's, as eq. 5 reads them
  ImpliedParameters implied;
  control::PoleSpec poles;     // the paper's design specification
  control::PvaGains gains;     // eq. 12 at the identified model
};

// fits the linear model to a checked log and fills the report
IdentifyReport IdentifyLinear(const LogSignals& log, const control::PlantModelParams& eq5_params,
                              const std::filesystem::path& profile_file,
                              const LinearFitOptions& options = {});

// the report as JSON (SI units, keys named with them)
nlohmann::ordered_json ReportJson(const IdentifyReport& r);

// the report as text for a terminal
std::string ReportText(const IdentifyReport& r);

// a robot profile fragment (YAML): pneumatics.valve.flow_gain_kg_per_s_v and
// pneumatics.friction.viscous_n_s_per_m as eq. 5 implies them, with comments
std::string RobotFragment(const IdentifyReport& r);

// measured y, the model's y (fit and validation parts) and u over time, as a PNG
void WriteFitFigure(const std::filesystem::path& png, const LogSignals& log,
                    const IdentifyReport& r);

}  // namespace pneumarm::identify
