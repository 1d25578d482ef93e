#include "pneumarm/control/pid_controller.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "pneumarm/input_error.hpp"

namespace pneumarm::control {
namespace {

const PidConfig& Checked(const PvaConfig& base, const PidConfig& law) {
  auto fail = [](const std::string& what) { throw InputError("PID controller: " + what); };
  if (!(law.design_mass_kg > 0.0) || !std::isfinite(law.design_mass_kg)) {
    fail("design_mass_kg must be > 0 kg, got " + std::to_string(law.design_mass_kg));
  }
  if (!(law.natural_frequency_rad_s > 0.0) || !std::isfinite(law.natural_frequency_rad_s)) {
    fail("natural_frequency_rad_s must be > 0, got " +
         std::to_string(law.natural_frequency_rad_s));
  }
  if (!(law.integral_limit_v >= 0.0) || !std::isfinite(law.integral_limit_v)) {
    fail("integral_limit_v must be >= 0 V, got " + std::to_string(law.integral_limit_v));
  }
  const PidGains g =
      PidGainsFromModel(Eq5(base.plant, law.design_mass_kg), law.natural_frequency_rad_s);
  if (g.kd < 0.0) {
    const LinearModel m = Eq5(base.plant, law.design_mass_kg);
    fail("natural_frequency_rad_s " + std::to_string(law.natural_frequency_rad_s) +
         " needs a negative derivative gain at " + std::to_string(law.design_mass_kg) +
         " kg: it must be at least " +
         std::to_string(std::sqrt((m.a1 - m.a2 * m.a2 / 4.0) / 2.0)) + " rad/s");
  }
  {
    // the repeated pair s^2 + a2/2 s + wn^2: |s| = wn when complex, else its faster root
    const LinearModel m = Eq5(base.plant, law.design_mass_kg);
    const double half_a2 = m.a2 / 2.0;
    const double wn = law.natural_frequency_rad_s;
    const double discriminant = half_a2 * half_a2 - 4.0 * wn * wn;
    const double fastest = discriminant <= 0.0 ? wn : (half_a2 + std::sqrt(discriminant)) / 2.0;
    RequireFollowedByTheLoop("PID controller", fastest, base.differentiator.period_s,
                             "pid.natural_frequency_rad_s (smaller)");
  }
  return law;
}

}  // namespace

PidGains PidGainsFromModel(const LinearModel& m, double wn) noexcept {
  PidGains g;
  g.kd = (m.a2 * m.a2 / 4.0 + 2.0 * wn * wn - m.a1) / m.b0;
  g.kp = m.a2 * wn * wn / m.b0;
  g.ki = wn * wn * wn * wn / m.b0;
  return g;
}

PidController::PidController(const PvaConfig& base, const PidConfig& law)
    : base_(base),
      law_(Checked(base, law)),
      gains_(PidGainsFromModel(Eq5(base.plant, law.design_mass_kg), law.natural_frequency_rad_s)),
      differentiator_(base.differentiator),
      dead_zone_(base.dead_zone) {
  Reset();
}

void PidController::Reset() noexcept {
  differentiator_.Reset();
  telemetry_ = {};
}

double PidController::Step(const ControllerInput& in) noexcept {
  const DerivativeEstimate est = differentiator_.Step(in.y_m);
  const double e = in.y_d_m - in.y_m;
  const double u_pd = gains_.kp * e + gains_.kd * (in.dy_d_m_per_s - est.velocity);
  // the command with the integrator as it stands: saturated in the error's direction,
  // integrating would only wind it up
  const double limit = base_.dead_zone.saturation_v;
  const double u_before = u_pd + telemetry_.integral_v;
  const bool pushing_out = (u_before >= limit && e > 0.0) || (u_before <= -limit && e < 0.0);
  telemetry_.integrating = !pushing_out && std::isfinite(e);
  if (telemetry_.integrating) {
    telemetry_.integral_v =
        std::clamp(telemetry_.integral_v + gains_.ki * e * base_.differentiator.period_s,
                   -law_.integral_limit_v, law_.integral_limit_v);
  }
  telemetry_.u_pid_v = u_pd + telemetry_.integral_v;
  telemetry_.estimate = est;
  telemetry_.u_v = dead_zone_.Apply(telemetry_.u_pid_v);
  return telemetry_.u_v;
}

}  // namespace pneumarm::control
