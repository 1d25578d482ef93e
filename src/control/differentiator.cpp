#include "pneumarm/control/differentiator.hpp"

namespace pneumarm::control {

Differentiator::Differentiator(const DifferentiatorConfig& config)
    : inv_period_(1.0 / config.period_s),
      velocity_filter_(config.velocity_filter, config.period_s),
      acceleration_filter_(config.acceleration_filter, config.period_s) {}

void Differentiator::Reset() noexcept {
  samples_ = 0;
  last_position_ = 0.0;
  estimate_ = {};
}

DerivativeEstimate Differentiator::Step(double position) noexcept {
  if (samples_ == 0) {
    samples_ = 1;
    last_position_ = position;
    return estimate_;
  }
  const double raw_velocity = (position - last_position_) * inv_period_;
  last_position_ = position;
  if (samples_ == 1) {
    // the first difference: the filters start at rest on it
    samples_ = 2;
    velocity_filter_.Reset(raw_velocity);
    estimate_.velocity = velocity_filter_.Step(raw_velocity);
    return estimate_;
  }
  const double velocity = velocity_filter_.Step(raw_velocity);
  const double raw_acceleration = (velocity - estimate_.velocity) * inv_period_;
  if (samples_ == 2) {
    samples_ = 3;
    acceleration_filter_.Reset(raw_acceleration);
  }
  estimate_.velocity = velocity;
  estimate_.acceleration = acceleration_filter_.Step(raw_acceleration);
  return estimate_;
}

}  // namespace pneumarm::control
