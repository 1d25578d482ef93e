#pragma once
// The piston's end stops: joint 1's range (the cylinder's end caps) as hard stops in
// MuJoCo 2.2.2's constraint solver. MuJoCo's own joint limit is a spring-damper that
// acts only once the joint is past the limit (the default solref 0.02 s let the piston
// overrun the stroke by about 8 mm at +-5 V). Here the limit's constraint row is made
// while the piston is within kEndStopReach_m of a stop, and its reference acceleration
// is the one that ends the semi-implicit Euler step exactly on the stop,
//
//   a_ref = -(r + dt v_r) / dt^2      (r: distance to the stop, v_r its rate),
//
// so that r' = r + dt (v_r + dt a) = 0. The solver's force is unilateral (it only
// pushes): the row does nothing while the free motion stays inside, and when it would
// cross it stops the piston on the end cap within that step, a perfectly inelastic
// impact. Its impedance d leaves (1 - d) of the free motion's overrun: the stop's
// compliance, at most (1 - d) v dt past the cap (2.7 um at 1.5 m/s and 1.8 ms), taken
// back in the next step. The energy the impact takes, the stop's work over the step's
// mean velocity (semi-implicit Euler: M (v' - v) = dt F, so F dt (v + v') / 2 is the
// kinetic energy's change), is what EndStopForce_n gives with the two velocities.

#include <mujoco/mujoco.h>

namespace pneumarm::sim {

// how far from a stop its constraint row is made [m of piston travel]: more than one
// physics step's travel at any speed the piston reaches (50 mm: 28 m/s at 1.8 ms); the
// Table 3 runs stay 130 mm from either end, so the rows never exist there
inline constexpr double kEndStopReach_m = 0.05;

// the stop rows' impedance d [-] (MuJoCo's solimp, both ends of its range)
inline constexpr double kEndStopImpedance = 0.999;

// makes `joint`'s limit the end stops: its margin kEndStopReach_m / gear [joint units]
// and its solimp d = kEndStopImpedance; gear_m is the piston travel per joint unit [m]
void ConfigureEndStops(mjModel* m, int joint, double gear_m);

// for mjcb_control, after MuJoCo's reference accelerations and before its constraint
// solver: gives each limit row of `joint` the reference acceleration that ends the step
// on the stop (above)
void HoldEndStops(const mjModel* m, mjData* d, int joint);

// the stops' force on the piston toward +y [N] from the last constraint solve (of the
// step just taken, after mj_step); gear_m as for ConfigureEndStops
double EndStopForce_n(const mjModel* m, const mjData* d, int joint, double gear_m);

}  // namespace pneumarm::sim
