#pragma once
// The cascade controller of the pneumatic-positioning literature (Guenther and Perondi,
// "Cascade controlled pneumatic positioning system with LuGre model based friction
// compensation", J. Braz. Soc. Mech. Sci. & Eng. 28(1), 2006, and their earlier work):
// the arm's motion and the chambers' force as two subsystems.
//   position loop: F_d = m (ddy_d + kv e' + kp e) + C_f v + F_c tanh(v_r / v_band),
//                  v_r = dy_d + (kp / kv) e
//     (the force the mechanics m y'' + C_f y' + friction = F needs for e'' + kv e' + kp e = 0,
//      with the model's viscous friction and a Coulomb estimate compensated along the
//      reference velocity v_r of the surface e' + (kp/kv) e: on a move the reference's
//      direction, at rest the error's, so that a stuck piston is pushed too)
//   force loop:    u = (gamma v + dF_d + k_f (F_d - F)) / beta,   F = A (p_a - p_b)
//     (the force dynamics of eq. 5's derivation, F' = beta u - gamma y', with
//      beta = b0 m = 4 A r R T k_q / V and gamma = a1 m = 4 r A^2 P0 / V, so that the force
//      error decays as exp(-k_f t)).
// Design rule: the position pair is the paper's dominant pair (PoleSpec: zeta, wn from
// the overshoot and settling time, kp = wn^2, kv = 2 zeta wn) and k_f its third pole
// (third_pole_ratio zeta wn): on the linear model the loop has the PVA's poles, but the
// acceleration is read from the measured chamber pressures instead of the position's
// second difference. m is the scheduling mass (nominal_mass_kg until a valid one).
// dF_d is differentiated analytically from the estimates (the reference's jerk is 0).
// What the design predicts on the rig: the position loop has no integral, so a piston
// held by the breakaway force F_s stays put while m kp |e| < F_s - F_c: on a plateau
// |e| < (F_s - F_c) / (m kp) (5.4 mm at 86.5 kg with the nominal profile's F_s = 40 N and
// F_c = 25 N compensated; F_s / (m kp), 14.3 mm, with none).

#include "pneumarm/control/controller.hpp"
#include "pneumarm/control/dead_zone_compensator.hpp"
#include "pneumarm/control/differentiator.hpp"
#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/control/pole_placement.hpp"
#include "pneumarm/control/pva_controller.hpp"

namespace pneumarm::control {

// the law's own settings (a plain struct filled from YAML)
struct CascadeConfig {
  // Coulomb friction estimate compensated along v_r's direction [N]; assumption: 0
  // (the design model's viscous C_f only) unless the rig's is known
  double coulomb_friction_n = 0.0;
  // speed of v_r over which the Coulomb term reaches its value (tanh) [m/s];
  // assumption: 1 mm/s
  double friction_velocity_band_m_per_s = 1e-3;
};

struct CascadeTelemetry {
  double force_n = 0.0;          // measured A (p_a - p_b)
  double force_desired_n = 0.0;  // F_d
  double u_v = 0.0;
  DerivativeEstimate estimate;
};

class CascadeController final : public Controller {
 public:
  // `base` gives the plant model, nominal mass, poles, differentiator and dead-zone
  // inverse; throws InputError for a bad setting
  CascadeController(const PvaConfig& base, const CascadeConfig& law);

  void Reset() noexcept override;
  double Step(const ControllerInput& input) noexcept override;
  double period_s() const noexcept override { return base_.differentiator.period_s; }

  double kp_per_s2() const noexcept { return kp_; }
  double kv_per_s() const noexcept { return kv_; }
  double kf_per_s() const noexcept { return kf_; }
  const CascadeTelemetry& telemetry() const noexcept { return telemetry_; }

 private:
  PvaConfig base_;
  CascadeConfig law_;
  double kp_;  // [1/s^2]
  double kv_;  // [1/s]
  double kf_;  // [1/s]
  double mass_kg_;
  Differentiator differentiator_;
  DeadZoneCompensator dead_zone_;
  CascadeTelemetry telemetry_;
};

}  // namespace pneumarm::control
