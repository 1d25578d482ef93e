#pragma once
// One sample of the plant, as the control cycle sees it: the same struct whether it
// came from the simulated sensors or from the I/O unit's registers. SI units,
// pressures absolute.

#include <limits>

namespace pneumarm::control {

struct Sample {
  double t_s = 0.0;                // sample time since the run started [s]
  double piston_position_m = 0.0;  // joint 1: position sensor on the piston
  double pressure_a_pa = 0.0;      // chamber A [Pa]
  double pressure_b_pa = 0.0;      // chamber B [Pa]
  double q3_m = 0.0;               // joint 3 (radial slide) encoder [m]
  double q4_rad = 0.0;             // joint 4 (wrist pitch) encoder [rad]
  // an equivalent mass supplied from outside the Steiner model [kg] (the simulation's
  // own inertia); NaN when the plant has none, as hardware has not
  double external_mass_kg = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace pneumarm::control
