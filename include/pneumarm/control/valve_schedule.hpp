#pragma once
// An open-loop valve schedule: piecewise-linear voltage segments, no feedback.

#include <vector>

namespace pneumarm::control {

// one piece of an open-loop valve schedule: from t_begin_s the voltage ramps
// linearly from u_begin_v to u_end_v until t_end_s (a step when they are equal)
struct ValveScheduleSegment {
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  double u_begin_v = 0.0;
  double u_end_v = 0.0;
};

// the valve voltage of an open-loop schedule at t_s [V] (0 outside every segment)
double ValveScheduleAt(const std::vector<ValveScheduleSegment>& schedule, double t_s) noexcept;

}  // namespace pneumarm::control
