#pragma once
// A controller written in Python in the one loop: any object with reset(cycle) and
// __call__(sample) -> volts (and, optionally, last_gains() -> (kp, kv, ka) for the log's
// gain columns), behind the library's ExternalController hook. Each period takes the
// GIL, points the run's one Sample view at the loop's sample and calls the object
// (vectorcall: no argument tuple, no copy). What the object raises is kept and the
// period's command is NaN, which ends the run in the safe state; RethrowIfFailed()
// then raises it in the caller.

#include <pybind11/pybind11.h>

#include <memory>
#include <optional>

#include "cycle_view.hpp"
#include "pneumarm/control/external_controller.hpp"
#include "sample_view.hpp"

namespace pneumarm::python {

namespace py = pybind11;

class PythonController final : public control::ExternalController {
 public:
  // `controller`: the Python object; checks (with the GIL held) that it has reset and
  // __call__, else raises TypeError; `period_s`: the run's control period [s]
  PythonController(py::object controller, double period_s);
  // with the GIL held: closes the cycle view and drops the Python objects
  ~PythonController() override;
  PythonController(const PythonController&) = delete;
  PythonController& operator=(const PythonController&) = delete;

  void Reset(const control::ControlCycle& cycle) noexcept override;
  double Command(const control::Sample& sample) noexcept override;
  control::FeedbackGains last_gains() const noexcept override { return gains_; }

  // raises (in the calling thread, GIL held) what the object raised during the run
  void RethrowIfFailed();
  bool failed() const noexcept { return error_.has_value(); }

 private:
  // keeps the Python error being raised (GIL held); the run's later periods return NaN
  void KeepError() noexcept;

  py::object controller_;
  py::object last_gains_;  // the object's last_gains, or None
  double period_s_;
  py::object sample_object_;   // the run's one pneumarm.Sample, a view
  SampleView* sample_ = nullptr;  // its C++ side
  py::object cycle_object_;    // pneumarm.Cycle of the run (once Reset)
  std::shared_ptr<CycleView> cycle_;
  control::FeedbackGains gains_;
  std::optional<py::error_already_set> error_;
};

}  // namespace pneumarm::python
