#pragma once
// A control law supplied from outside the library (a Python object, a user's own C++
// class): the control cycle hands it the period's whole Sample and takes its valve
// command in place of its own controller's; the cycle still samples the references,
// computes the Steiner mass and fills the Telemetry around it, so the log is the same
// as for the built-in laws.
//
// Real-time rules (the control cycle's, control_cycle.hpp): Command() is called once
// per control period from the loop's thread and must return well within the period on
// hardware; it must not throw (a law that fails returns a non-finite command: the
// loop's safety monitor then ends the run in the safe state, 0 V, and the owner of the
// law reports why). Allocation and I/O inside it are the law's own business: a law
// that needs hard real time must avoid them, as the built-in ones do.

#include "pneumarm/control/controller.hpp"
#include "pneumarm/control/sample.hpp"

namespace pneumarm::control {

class ControlCycle;

class ExternalController {
 public:
  virtual ~ExternalController() = default;

  // before the first period and on every ControlCycle::Reset: forget all history; `cycle`
  // (its references, its Steiner law, InputFor) stays valid until the cycle is destroyed
  virtual void Reset(const ControlCycle& cycle) noexcept = 0;
  // one control period: the valve command [V] for the period that starts at sample.t_s
  // (clamped by the cycle to the valve's range; NaN stops the loop in the safe state)
  virtual double Command(const Sample& sample) noexcept = 0;
  // the gains of the last Command(), for the telemetry (zeros for a law without)
  virtual FeedbackGains last_gains() const noexcept { return {}; }
};

}  // namespace pneumarm::control
