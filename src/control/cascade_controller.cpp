#include "pneumarm/control/cascade_controller.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>

#include "pneumarm/input_error.hpp"

namespace pneumarm::control {
namespace {

const CascadeConfig& Checked(const PvaConfig& base, const CascadeConfig& law) {
  auto fail = [](const std::string& what) { throw InputError("cascade controller: " + what); };
  if (!(base.nominal_mass_kg > 0.0) || !std::isfinite(base.nominal_mass_kg)) {
    fail("nominal_mass_kg must be > 0 kg, got " + std::to_string(base.nominal_mass_kg));
  }
  if (!(law.coulomb_friction_n >= 0.0) || !std::isfinite(law.coulomb_friction_n)) {
    fail("coulomb_friction_n must be >= 0 N, got " + std::to_string(law.coulomb_friction_n));
  }
  if (!(law.friction_velocity_band_m_per_s > 0.0) ||
      !std::isfinite(law.friction_velocity_band_m_per_s)) {
    fail("friction_velocity_band_m_per_s must be > 0, got " +
         std::to_string(law.friction_velocity_band_m_per_s));
  }
  // the position and force loops' poles: the PVA's design poles
  double fastest = 0.0;
  for (const std::complex<double>& pole :
       DesiredPoles(DesignDominantPair(base.poles), base.poles.third_pole_ratio)) {
    fastest = std::max(fastest, std::abs(pole));
  }
  RequireFollowedByTheLoop("cascade controller", fastest, base.differentiator.period_s,
                           "poles.settling_time_s (longer) or poles.third_pole_ratio (smaller)");
  return law;
}

}  // namespace

CascadeController::CascadeController(const PvaConfig& base, const CascadeConfig& law)
    : base_(base), law_(Checked(base, law)), differentiator_(base.differentiator),
      dead_zone_(base.dead_zone) {
  const DominantPair pair = DesignDominantPair(base.poles);
  kp_ = pair.natural_frequency_rad_s * pair.natural_frequency_rad_s;
  kv_ = 2.0 * pair.damping_ratio * pair.natural_frequency_rad_s;
  kf_ = base.poles.third_pole_ratio * pair.damping_ratio * pair.natural_frequency_rad_s;
  Reset();
}

void CascadeController::Reset() noexcept {
  differentiator_.Reset();
  mass_kg_ = base_.nominal_mass_kg;
  telemetry_ = {};
}

double CascadeController::Step(const ControllerInput& in) noexcept {
  const DerivativeEstimate est = differentiator_.Step(in.y_m);
  if (in.mass_kg > 0.0 && std::isfinite(in.mass_kg)) mass_kg_ = in.mass_kg;
  const double m = mass_kg_;
  const LinearModel model = Eq5(base_.plant, m);
  const double beta = model.b0 * m, gamma = model.a1 * m, c_f = model.a2 * m;
  const double e = in.y_d_m - in.y_m;
  const double de = in.dy_d_m_per_s - est.velocity;
  const double dde = in.ddy_d_m_per_s2 - est.acceleration;
  const double band = law_.friction_velocity_band_m_per_s;
  // along the reference velocity of the position loop's surface, v_r = dy_d + (kp/kv) e:
  // on a move the reference's direction, at rest the error's, so that a piston stuck
  // off its target is pushed by the Coulomb estimate too (Slotine and Li 1991, sec. 8.1)
  const double v_r = in.dy_d_m_per_s + (kp_ / kv_) * e;
  const double coulomb = law_.coulomb_friction_n * std::tanh(v_r / band);
  const double f_d = m * (in.ddy_d_m_per_s2 + kv_ * de + kp_ * e) + c_f * est.velocity + coulomb;
  // its time derivative from the estimates (the reference's jerk taken as 0; the
  // Coulomb term's, which is zero off the reversals, left out)
  const double df_d = m * (kv_ * dde + kp_ * de) + c_f * est.acceleration;
  const double force = base_.plant.piston_area_m2 * (in.p_a_pa - in.p_b_pa);
  const double u = (gamma * est.velocity + df_d + kf_ * (f_d - force)) / beta;
  telemetry_.force_n = force;
  telemetry_.force_desired_n = f_d;
  telemetry_.estimate = est;
  telemetry_.u_v = dead_zone_.Apply(u);
  return telemetry_.u_v;
}

}  // namespace pneumarm::control
