#pragma once
// Sliding-mode control of the third-order model of eq. 5 with a boundary layer (the
// classic law of Slotine and Li, "Applied Nonlinear Control", 1991, ch. 7, as applied to
// pneumatic servos by e.g. Bone and Ning, "Experimental comparison of position tracking
// control algorithms for pneumatic cylinder actuators", IEEE/ASME Trans. Mechatronics
// 12(5), 2007). With e = y_d - y and the model y''' = -a2 y'' - a1 y' + b0 u:
//   surface      s = e'' + 2 lambda e' + lambda^2 e       ((d/dt + lambda)^2 e = 0 on it)
//   equivalent   u_eq = (a1 dy_d + a2 ddy_d + (2 lambda - a2) e'' + (lambda^2 - a1) e') / b0
//   switching    u_sw = K sat(s / phi)                   [V]
//   u = u_eq + u_sw, then the valve's dead-zone inverse and saturation.
// Design rule: lambda puts the double pole of the surface at the 2 % settling time
// (a critically damped pair settles in 5.834 / lambda); inside the boundary layer the
// switching term is linear, K s / phi = (r / b0) s, which places the third closed-loop
// pole at -r = -reaching_pole_ratio * lambda: the loop linearised inside the layer is
// the PVA with the poles {-lambda, -lambda, -r} (pole_placement.hpp's eq. 12 on them).
// phi = b0 K / r follows from K (the switching authority, in volts) and r. The model
// (b0, a1, a2) is eq. 5 at the nominal mass: the switching term covers the mass's
// variation, as far as K reaches. The derivatives come from the Differentiator.

#include "pneumarm/control/controller.hpp"
#include "pneumarm/control/dead_zone_compensator.hpp"
#include "pneumarm/control/differentiator.hpp"
#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/control/pole_placement.hpp"
#include "pneumarm/control/pva_controller.hpp"

namespace pneumarm::control {

// the law's own settings (a plain struct filled from YAML)
struct SlidingModeConfig {
  // 2 % settling time of the surface's double pole [s]; 1.4 s as the paper's PVA
  double settling_time_s = 1.4;
  // the boundary layer's pole over lambda [-]; 10 as the PVA's third pole
  double reaching_pole_ratio = 10.0;
  // the switching term's amplitude K [V]; assumption: a fifth of the valve's 5 V,
  // which the layer reaches at |s| = phi
  double switching_gain_v = 1.0;
};

// what one Step() computed, for logging
struct SlidingModeTelemetry {
  double s_m_per_s2 = 0.0;   // the sliding variable
  double u_eq_v = 0.0;       // equivalent control
  double u_sw_v = 0.0;       // switching term
  double u_v = 0.0;          // valve command returned
  DerivativeEstimate estimate;
};

class SlidingModeController final : public Controller {
 public:
  // `base` gives the plant model, nominal mass, differentiator and dead-zone inverse;
  // throws InputError for a bad setting
  SlidingModeController(const PvaConfig& base, const SlidingModeConfig& law);

  void Reset() noexcept override;
  double Step(const ControllerInput& input) noexcept override;
  double period_s() const noexcept override { return base_.differentiator.period_s; }
  // the linearisation inside the boundary layer (eq. 12 on the design poles)
  FeedbackGains last_gains() const noexcept override {
    return {linear_.kp, linear_.kv, linear_.ka};
  }

  double lambda_rad_s() const noexcept { return lambda_; }
  double reaching_pole_rad_s() const noexcept { return reaching_; }
  double boundary_layer_m_per_s2() const noexcept { return phi_; }
  // the poles the linearised loop has on the nominal model [1/s]
  Poles design_poles() const noexcept;
  const SlidingModeTelemetry& telemetry() const noexcept { return telemetry_; }

 private:
  PvaConfig base_;
  SlidingModeConfig law_;
  LinearModel model_;
  double lambda_;
  double reaching_;
  double phi_;
  PvaGains linear_;
  Differentiator differentiator_;
  DeadZoneCompensator dead_zone_;
  SlidingModeTelemetry telemetry_;
};

}  // namespace pneumarm::control
