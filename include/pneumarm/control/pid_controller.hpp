#pragma once
// The industrial baseline: PID on the position error, the derivative on the measured
// velocity, with anti-windup and the valve's dead-zone inverse (DeadZoneCompensator):
//   u = kp e + ki integral(e) + kd (dy_d - v),  then the dead-zone inverse and saturation.
// Design rule on eq. 5, G(s) = b0 / (s (s^2 + a2 s + a1)): the closed loop's
// characteristic polynomial is
//   s^4 + a2 s^3 + (a1 + b0 kd) s^2 + b0 kp s + b0 ki,
// whose s^3 coefficient no PID gain reaches: the four poles sum to -a2 whatever the
// gains (a PID adds stiffness, not damping, to the lightly damped pneumatic spring;
// the reason the paper's PVA feeds back the acceleration). The gains place them as a
// repeated pair of equal real parts, the fastest decay that sum allows:
//   (s^2 + (a2/2) s + wn^2)^2  ->  kd = (a2^2/4 + 2 wn^2 - a1) / b0,
//                                  kp = a2 wn^2 / b0,  ki = wn^4 / b0,
// at the design mass; the error then decays as exp(-a2 t / 4) (settling 16 / a2, some
// 11 s at 180.5 kg) and a ramp is followed with no steady error (the loop is of type 2).
// All coefficients of eq. 5 scale as 1/m, and Routh-Hurwitz on the quartic gives a loop
// stable at every mass m < m_design (1 + a2^2 / (4 wn^2)) and at every lighter one: a
// heavier arm destabilises it, so the gains are designed at the heaviest mass the run
// reaches (Table 2's 180.5 kg), not at the PVA's nominal 134 kg (at 5 rad/s, designed
// at 134 kg, the loop is unstable beyond 139 kg).
// Anti-windup: the integrator is frozen while the command is saturated in the
// direction of the error (conditional integration, Astrom and Hagglund, "Advanced PID
// Control", 2006, sec. 3.5), and its share of the command is held within
// +-integral_limit_v.

#include "pneumarm/control/controller.hpp"
#include "pneumarm/control/dead_zone_compensator.hpp"
#include "pneumarm/control/differentiator.hpp"
#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/control/pole_placement.hpp"
#include "pneumarm/control/pva_controller.hpp"

namespace pneumarm::control {

// the law's own settings (a plain struct filled from YAML)
struct PidConfig {
  // the mass the gains are designed at [kg]: Table 2's heaviest Steiner mass (see above)
  double design_mass_kg = 180.5;
  // the repeated pair's natural frequency [rad/s]; kd >= 0 needs
  // wn >= sqrt((a1 - a2^2/4) / 2), 3.2 rad/s at 180.5 kg on Table 1; assumption:
  // 3.5 rad/s, near that bound, for the widest mass range above the design mass
  double natural_frequency_rad_s = 3.5;
  // bound on the integrator's share of the command [V]; assumption: 2 V, enough to
  // hold the arm's weight-free joint against the valve's offsets
  double integral_limit_v = 2.0;
};

struct PidGains {
  double kp = 0.0;  // [V/m]
  double ki = 0.0;  // [V/(m s)]
  double kd = 0.0;  // [V s/m]
};

// eq. 5's PID gains for the repeated pair at wn (see above; kd may come out < 0)
PidGains PidGainsFromModel(const LinearModel& model, double natural_frequency_rad_s) noexcept;

// what one Step() computed, for logging
struct PidTelemetry {
  double integral_v = 0.0;  // the integrator's share of the command
  bool integrating = true;  // false while anti-windup holds the integrator
  double u_pid_v = 0.0;     // before the dead-zone inverse
  double u_v = 0.0;         // valve command returned
  DerivativeEstimate estimate;
};

class PidController final : public Controller {
 public:
  // `base` gives the plant model, differentiator and dead-zone inverse; throws
  // InputError for a bad setting or a natural frequency that needs kd < 0
  PidController(const PvaConfig& base, const PidConfig& law);

  void Reset() noexcept override;
  double Step(const ControllerInput& input) noexcept override;
  double period_s() const noexcept override { return base_.differentiator.period_s; }
  // kp and kd (kv), no acceleration gain
  FeedbackGains last_gains() const noexcept override { return {gains_.kp, gains_.kd, 0.0}; }

  const PidGains& gains() const noexcept { return gains_; }
  const PidTelemetry& telemetry() const noexcept { return telemetry_; }

 private:
  PvaConfig base_;
  PidConfig law_;
  PidGains gains_;
  Differentiator differentiator_;
  DeadZoneCompensator dead_zone_;
  PidTelemetry telemetry_;
};

}  // namespace pneumarm::control
