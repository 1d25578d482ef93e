#pragma once
// The Sample a Python controller is called with: a read-only view of the loop's own
// control::Sample for the period (one object made per run, pointed at the period's
// sample before each call: nothing is copied or allocated per period), or a Sample of
// its own made in Python (to call a controller by hand). A view kept after its call
// refuses to be read (copy() keeps the values).

#include "pneumarm/control/sample.hpp"

namespace pneumarm::python {

class SampleView {
 public:
  // a sample of its own, with `values`
  explicit SampleView(const control::Sample& values) : own_(values), sample_(&own_) {}
  // a view of nothing until Point() is called
  SampleView() = default;
  SampleView(const SampleView&) = delete;
  SampleView& operator=(const SampleView&) = delete;

  // views `sample` (null: the period is over)
  void Point(const control::Sample* sample) noexcept { sample_ = sample; }
  // the sample viewed; throws std::runtime_error when the period it viewed is over
  const control::Sample& get() const;

 private:
  control::Sample own_;
  const control::Sample* sample_ = nullptr;
};

}  // namespace pneumarm::python
