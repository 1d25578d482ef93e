#include "pneumarm/control/table2.hpp"

#include <cstddef>
#include <utility>
#include <vector>

namespace pneumarm::control {
namespace {

using Seg = TrajectorySegment;

// plateaus at values[i] joined by 3 s quintics starting at the given times; the
// first plateau starts at 0 s and the last ends at 60 s
Trajectory Staircase(const std::vector<double>& values, const std::vector<double>& starts) {
  constexpr double kTransition_s = 3.0;
  constexpr double kEnd_s = 60.0;
  std::vector<Seg> segments;
  double t = 0.0;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    segments.push_back(Seg::Plateau(t, starts[i], values[i]));
    segments.push_back(Seg::MinimumJerk(starts[i], starts[i] + kTransition_s, values[i],
                                        values[i + 1]));
    t = starts[i] + kTransition_s;
  }
  segments.push_back(Seg::Plateau(t, kEnd_s, values.back()));
  return Trajectory(std::move(segments));
}

}  // namespace

Trajectory Table2Joint1() {
  return Staircase({0.13, 0.225, 0.32, 0.225, 0.13}, {10.0, 23.0, 36.0, 49.0});
}

Trajectory Table2Joint3() {
  return Staircase({0.0, 0.25, 0.3, 0.25, 0.0}, {10.0, 23.0, 36.0, 49.0});
}

Trajectory Table2Joint4() { return Staircase({2.817, 0.1185, 2.817}, {23.0, 36.0}); }

}  // namespace pneumarm::control
