#pragma once
// The desired trajectories of the paper's Table 2 over 0-60 s, with the typos that
// DESIGN.md lists corrected: the polynomials are minimum-jerk quintics, the 4th
// joint's 36-39 s segment uses (t - 36)/3, and the 3rd joint's 49-52 s segment
// starts from +0.25 (the printed +0.225) and ends on 0.

#include "pneumarm/control/trajectory.hpp"

namespace pneumarm::control {

// joint 1: piston position y [m], 0.13 -> 0.225 -> 0.32 -> 0.225 -> 0.13
Trajectory Table2Joint1();
// joint 3: radial (prismatic) displacement [m], 0 -> 0.25 -> 0.3 -> 0.25 -> 0
Trajectory Table2Joint3();
// joint 4: wrist rotation [rad], 2.817 -> 0.1185 -> 2.817
Trajectory Table2Joint4();

}  // namespace pneumarm::control
