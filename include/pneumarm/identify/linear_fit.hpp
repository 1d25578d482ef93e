#pragma once
// The linear model the controllers are designed on (eqs. 4-5),
//   G(s) = Y(s)/U(s) = b0 / (s^3 + a2 s^2 + a1 s),
// identified in continuous time from a log of valve command u [V] and measured piston
// position y [m] by an output-error fit: the model is simulated from the logged u
// (zero-order hold, one RK4 step per sample) and (b0, a1, a2), an input offset and the
// initial state are fitted to the measured y with Ceres. The quantisation and noise of
// y enter only the residual, not the regressors, so they do not bias the estimates as
// a least-squares fit on differentiated y would. The fit starts from a state-variable
// filter estimate (linear least squares on the log passed through (l/(s+l))^4).
// The first part of the log is fitted, the rest kept for validation.

#include <array>
#include <cstddef>
#include <vector>

#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/identify/log_signals.hpp"

namespace pneumarm::identify {

struct LinearFitOptions {
  double validation_fraction = 0.25;     // last part of the log kept out of the fit [-]
  double filter_bandwidth_rad_s = 20.0;  // l of the state-variable filter [rad/s]
  int max_iterations = 200;              // Levenberg-Marquardt iterations
  int max_delay_periods = 5;  // input delays 0..this many sample periods are tried [-]
};

// the fitted model and how well it predicts
struct LinearFit {
  control::LinearModel model;    // b0 [m/(V s^3)], a1 [1/s^2], a2 [1/s]
  control::LinearModel initial;  // the state-variable-filter estimate the fit started from
  control::LinearModel std_error;  // one standard error of b0, a1, a2 (Ceres covariance
                                   // scaled by the residual variance; white-noise
                                   // assumption, so optimistic for coloured residuals)
  double input_offset_v = 0.0;   // u0: the model is driven by u + u0 [V]
  int input_delay_periods = 0;   // d: the model is driven by u(t - d period) (the loop's
                                 // delay beyond the zero-order hold), the best of those tried
  std::array<double, 3> initial_state{};  // y [m], dy/dt [m/s], d2y/dt2 [m/s^2] at t0
  std::vector<double> predicted_y_m;  // the model's y over the whole log [m]
  std::size_t fit_samples = 0;   // rows [0, fit_samples) were fitted
  double nrmse_fit = 0.0;        // |y - y_model| / |y - mean y| over the fitted rows [-]
  double nrmse_validation = 0.0; // the same over the held-out rows [-]
  int iterations = 0;            // Levenberg-Marquardt iterations, summed over the delays tried
  bool converged = false;
};

// fits eq. 4's structure to a log checked by CheckLogSignals; throws InputError if
// the log has too few rows for both parts or the fit finds no stable positive model
LinearFit FitLinearModel(const LogSignals& log, const LinearFitOptions& options = {});

// the model's y for command u (held per sample of period_s) from `state0`, with the
// input offset and u delayed by `delay_periods` samples (0 before the log starts): the
// simulation the fit uses
std::vector<double> SimulateLinearModel(const control::LinearModel& model, double input_offset_v,
                                        const std::array<double, 3>& state0,
                                        const std::vector<double>& u_v, double period_s,
                                        int delay_periods = 0);

// what eq. 5 says a model means physically, given the other Table 1 quantities
struct ImpliedParameters {
  double mass_kg = 0.0;                 // m_E = 4 r A^2 P0 / (V a1)
  double flow_gain_kg_per_s_v = 0.0;    // k_q = b0 m_E V / (4 A r R T)
  double viscous_n_s_per_m = 0.0;       // C_f = a2 m_E
};
ImpliedParameters ImpliedByEq5(const control::PlantModelParams& params,
                               const control::LinearModel& model);

// normalised root-mean-square error |y - y_model| / |y - mean y| over [begin, end)
double Nrmse(const std::vector<double>& y, const std::vector<double>& y_model, std::size_t begin,
             std::size_t end);

}  // namespace pneumarm::identify
