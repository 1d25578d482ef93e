#include "pneumarm/control/sliding_mode_controller.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "pneumarm/input_error.hpp"

namespace pneumarm::control {
namespace {

// (1 + x) exp(-x) = 0.02: the 2 % settling of a critically damped pair, x = lambda t
constexpr double kCriticalSettlingConstants = 5.834;

const SlidingModeConfig& Checked(const PvaConfig& base, const SlidingModeConfig& law) {
  auto fail = [](const std::string& what) { throw InputError("sliding-mode controller: " + what); };
  if (!(base.nominal_mass_kg > 0.0) || !std::isfinite(base.nominal_mass_kg)) {
    fail("nominal_mass_kg must be > 0 kg, got " + std::to_string(base.nominal_mass_kg));
  }
  if (!(law.settling_time_s > 0.0) || !std::isfinite(law.settling_time_s)) {
    fail("settling_time_s must be > 0 s, got " + std::to_string(law.settling_time_s));
  }
  if (!(law.reaching_pole_ratio > 1.0) || !std::isfinite(law.reaching_pole_ratio)) {
    fail("reaching_pole_ratio must be > 1, got " + std::to_string(law.reaching_pole_ratio));
  }
  if (!(law.switching_gain_v > 0.0) || !std::isfinite(law.switching_gain_v)) {
    fail("switching_gain_v must be > 0 V, got " + std::to_string(law.switching_gain_v));
  }
  // the boundary layer's pole, the design's fastest
  RequireFollowedByTheLoop(
      "sliding-mode controller",
      law.reaching_pole_ratio * kCriticalSettlingConstants / law.settling_time_s,
      base.differentiator.period_s,
      "sliding_mode.settling_time_s (longer) or sliding_mode.reaching_pole_ratio (smaller)");
  return law;
}

}  // namespace

SlidingModeController::SlidingModeController(const PvaConfig& base, const SlidingModeConfig& law)
    : base_(base),
      law_(Checked(base, law)),
      model_(Eq5(base.plant, base.nominal_mass_kg)),
      lambda_(kCriticalSettlingConstants / law.settling_time_s),
      reaching_(law.reaching_pole_ratio * lambda_),
      phi_(model_.b0 * law.switching_gain_v / reaching_),
      linear_(GainsFromModel(model_, CoefficientsFromPoles(design_poles()))),
      differentiator_(base.differentiator),
      dead_zone_(base.dead_zone) {
  Reset();
}

Poles SlidingModeController::design_poles() const noexcept {
  return {std::complex<double>(-lambda_, 0.0), std::complex<double>(-lambda_, 0.0),
          std::complex<double>(-reaching_, 0.0)};
}

void SlidingModeController::Reset() noexcept {
  differentiator_.Reset();
  telemetry_ = {};
}

double SlidingModeController::Step(const ControllerInput& in) noexcept {
  const DerivativeEstimate est = differentiator_.Step(in.y_m);
  const double e = in.y_d_m - in.y_m;
  const double de = in.dy_d_m_per_s - est.velocity;
  const double dde = in.ddy_d_m_per_s2 - est.acceleration;
  const double l = lambda_;
  const double s = dde + 2.0 * l * de + l * l * e;
  const LinearModel& m = model_;
  const double u_eq = (m.a1 * in.dy_d_m_per_s + m.a2 * in.ddy_d_m_per_s2 +
                       (2.0 * l - m.a2) * dde + (l * l - m.a1) * de) /
                      m.b0;
  const double u_sw = law_.switching_gain_v * std::clamp(s / phi_, -1.0, 1.0);
  telemetry_.s_m_per_s2 = s;
  telemetry_.u_eq_v = u_eq;
  telemetry_.u_sw_v = u_sw;
  telemetry_.estimate = est;
  telemetry_.u_v = dead_zone_.Apply(u_eq + u_sw);
  return telemetry_.u_v;
}

}  // namespace pneumarm::control
