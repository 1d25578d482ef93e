#pragma once
// Hysteresis of the proportional valve's command-to-opening characteristic, as a play
// (backlash) operator of full width w between the commanded spool position
// x_cmd = (u - u_null) / u_max and the reference r the spool is driven toward:
//
//   r <- clamp(r, x_cmd - w / 2, x_cmd + w / 2)
//
// The reference follows the command only once the command has moved half the play past
// it, so a slow command sweep opens the valve w / 2 later than the ideal valve on the
// way up and closes it w / 2 earlier on the way down: a loop of width w in flow against
// command, independent of the rate (datasheets quote this as "hysteresis, % of full
// scale": below 1 % for valves with a position-controlled spool, the Festo MPYE class,
// a few % for direct-acting proportional-solenoid valves). w is in spool half strokes
// and the full scale is the whole +-5 V span, two half strokes: x % of full scale is
// w = 2 x / 100. The play sits before the spool's own dynamics;
// w = ValveParams::hysteresis_fraction, 0 for none.

#include "pneumarm/pneumatics/valve.hpp"

namespace pneumarm::pneumatics {

// the play operator: the previous output clamped to [input - width / 2, input + width / 2]
// (width >= 0, in the units of input; width 0 gives the input back)
double PlayOperator(double width, double previous_output, double input);

// the spool reference after the valve's play at command u [V], from the previous
// reference [-] (both in [-1, 1])
double HystereticSpoolReference(const ValveParams& p, double previous_reference, double command_v);

}  // namespace pneumarm::pneumatics
