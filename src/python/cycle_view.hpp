#pragma once
// The control cycle a Python controller runs in, as its reset(cycle) receives it: a
// view of the loop's own control::ControlCycle for the run (its references, its Steiner
// law, what it would give a feedback controller), shared with the controllers that
// keep it, and closed when the run ends, so that a controller kept after the run
// refuses to read a cycle that is gone.

#include <string>

#include "pneumarm/control/control_cycle.hpp"

namespace pneumarm::python {

class CycleView {
 public:
  // the view of `cycle`, which runs every `period_s` [s]
  CycleView(const control::ControlCycle& cycle, double period_s)
      : cycle_(&cycle), period_s_(period_s) {}

  // the cycle; throws std::runtime_error once the run has ended
  const control::ControlCycle& get() const;
  // the control period [s]
  double period_s() const noexcept { return period_s_; }
  // the run has ended
  void Close() noexcept { cycle_ = nullptr; }

 private:
  const control::ControlCycle* cycle_;
  double period_s_;
};

}  // namespace pneumarm::python
