#include "pneumarm/control/differentiator.hpp"

namespace pneumarm::control {

Differentiator::Differentiator(const DifferentiatorConfig& config)
    : inv_period_(1.0 / config.period_s),
      velocity_filter_(config.velocity_filter, config.period_s),
      acceleration_filter_(config.acceleration_filter, config.period_s) {}

void Differentiator::Reset() noexcept {
  started_ = false;
  last_position_ = 0.0;
  estimate_ = {};
}

DerivativeEstimate Differentiator::Step(double position) noexcept {
  if (!started_) {
    // the measured state: this position, at rest, the filters at rest on 0
    started_ = true;
    last_position_ = position;
    velocity_filter_.Reset(0.0);
    acceleration_filter_.Reset(0.0);
    estimate_ = {};
    return estimate_;
  }
  const double raw_velocity = (position - last_position_) * inv_period_;
  last_position_ = position;
  const double velocity = velocity_filter_.Step(raw_velocity);
  const double raw_acceleration = (velocity - estimate_.velocity) * inv_period_;
  estimate_.velocity = velocity;
  estimate_.acceleration = acceleration_filter_.Step(raw_acceleration);
  return estimate_;
}

}  // namespace pneumarm::control
