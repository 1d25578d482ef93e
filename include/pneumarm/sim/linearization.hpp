#pragma once
// Small-signal identification of the first joint from the MuJoCo model with the
// pneumatic actuator: the transfer function from valve voltage u [V] to piston
// position y [m] around mid-stroke, fitted with the structure of the paper's eq. 4,
//   G(s) = b0 / (s^3 + a2 s^2 + a1 s),
// from the frequency response of the central-difference linearisation of one physics
// step, with joint 1's armature set to give the wanted m_E. a1 and a2 come from the
// response to a force on joint 1 (defined even inside the valve's dead zone), b0 from
// the response to the valve voltage.

#include <mujoco/mujoco.h>

#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/pneumatics/pneumatic_actuator.hpp"
#include "pneumarm/spec/robot_profile.hpp"

namespace pneumarm::sim {

// the operating point and fit band
struct LinearizationOptions {
  double mass_kg = 134.0;        // equivalent mass m_E = M[0,0] / gear^2 to set [kg]
  double command_v = 0.0;        // valve command (spool at rest there) [V]
  double band_low_factor = 0.3;  // fit band [rad/s] as multiples of eq. 5's sqrt(a1) [-]
  double band_high_factor = 3.0;
  int frequencies = 40;  // log-spaced points in the band
};

// the identified model, eq. 5 at the same mass, and the fit quality
struct Linearization {
  control::LinearModel identified;
  control::LinearModel eq5;
  double fit_relative_residual = 0.0;  // rms of |fit - G| / |G| over the band
  double band_low_rad_per_s = 0.0;     // the band actually used [rad/s]
  double band_high_rad_per_s = 0.0;
};

// eq. 5's parameters from the actuator's (spec/robot_profile.hpp)
using spec::Eq5Params;

// the actuator parameters of the "ideal" plant eq. 5 describes: linear flow with
// k_q, no dead zone, no leakage, dead volumes of 1e-6 V, viscous friction only, a
// spool 50 times faster than the default
pneumatics::ActuatorParams IdealisedParams(const pneumatics::ActuatorParams& p);

// linearises `m` (written pneumatic parameters, callbacks installed) with joint 1 at
// mid-stroke, the other joints at qpos0 held by their servos, chambers at P0; throws
// InputError if the wanted mass is below what the model has without armature
Linearization LinearizePiston(const mjModel* m, const LinearizationOptions& options);

}  // namespace pneumarm::sim
