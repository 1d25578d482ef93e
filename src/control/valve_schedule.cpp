#include "pneumarm/control/valve_schedule.hpp"

namespace pneumarm::control {

double ValveScheduleAt(const std::vector<ValveScheduleSegment>& schedule, double t_s) noexcept {
  for (const ValveScheduleSegment& s : schedule) {
    if (t_s >= s.t_begin_s && t_s < s.t_end_s) {
      const double f = (t_s - s.t_begin_s) / (s.t_end_s - s.t_begin_s);
      return s.u_begin_v + f * (s.u_end_v - s.u_begin_v);
    }
  }
  return 0.0;
}

}  // namespace pneumarm::control
