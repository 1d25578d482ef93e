#pragma once
// Velocity and acceleration of the measured position by backward differences at the
// control period, as the paper obtains them ("numerical differentiation of the
// position data"), each optionally low-passed:
//   v_k = LP((y_k - y_{k-1}) / T),  a_k = LP((v_k - v_{k-1}) / T).
// Unfiltered, v_k is exact for a quadratic at t_k - T/2 and a_k for a cubic at t_k - T.
// It starts from the measured state: the first sample after Reset is the position, at
// rest (velocity and acceleration 0, the filters at rest on 0), and every later sample
// is differenced and filtered from there, so a start behaves as if the position had
// been at rest for ever (a sensor step at the start is filtered like any other).

#include "pneumarm/control/low_pass_filter.hpp"

namespace pneumarm::control {

// differentiator settings (a plain struct filled from YAML)
struct DifferentiatorConfig {
  double period_s = 1.8e-3;  // sample (control) period [s], the paper's 1.8 ms
  LowPassConfig velocity_filter;      // on the differenced velocity (default: off)
  LowPassConfig acceleration_filter;  // on the differenced acceleration (default: off)
};

// the estimated derivatives of the position
struct DerivativeEstimate {
  double velocity = 0.0;      // [m/s]
  double acceleration = 0.0;  // [m/s^2]
};

// backward-difference differentiator with optional low-pass filters
class Differentiator {
 public:
  // throws InputError for a bad period or cutoff (see LowPassFilter)
  explicit Differentiator(const DifferentiatorConfig& config);

  // forgets the history: the next sample is taken as being at rest
  void Reset() noexcept;
  // one position sample [m], one period after the previous; returns the estimate.
  // The first sample after Reset() is the starting position at rest (estimate 0: no
  // jump from zero is differentiated); from the second on, the differences of the
  // position from there, through the filters started at rest.
  DerivativeEstimate Step(double position) noexcept;

  // the last estimate
  const DerivativeEstimate& estimate() const noexcept { return estimate_; }

 private:
  double inv_period_;
  LowPassFilter velocity_filter_;
  LowPassFilter acceleration_filter_;
  bool started_ = false;  // a sample came since Reset()
  double last_position_ = 0.0;
  DerivativeEstimate estimate_;
};

}  // namespace pneumarm::control
