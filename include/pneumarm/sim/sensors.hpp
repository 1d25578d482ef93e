#pragma once
// The first joint's sensors: the magnetostrictive piston position sensor and the two
// chamber pressure transducers, each with seeded Gaussian noise and quantisation.
// Deterministic: the same parameters and seeds give the same readings everywhere.

#include <cstdint>
#include <random>

#include "pneumarm/spec/robot_profile.hpp"

namespace pneumarm::sim {

// sensor parameters: the robot profile's `sensors:` (spec/robot_profile.hpp declares them)
using spec::SensorParams;

// throws InputError for a negative resolution or noise level
void Validate(const SensorParams& p);

// value quantised to the nearest multiple of `step` (unchanged for step = 0)
double Quantise(double value, double step);

// the sensors of one simulation: one noise stream, advanced by every reading
class SensorModel {
 public:
  // the stream is seeded from params.seed and run_seed together
  SensorModel(const SensorParams& params, std::uint64_t run_seed);

  // piston position reading [m] of the true position [m]
  double Position_m(double true_position_m);
  // chamber pressure reading [Pa] of the true absolute pressure [Pa]
  double Pressure_pa(double true_pressure_pa);

  // a standard normal sample from the stream (Box-Muller on a 64-bit Mersenne twister,
  // portable bit for bit)
  double StandardNormal();

  // the parameters it was made with
  const SensorParams& params() const { return params_; }

 private:
  SensorParams params_;
  std::mt19937_64 engine_;  // its output is fixed by the C++ standard
  double spare_ = 0.0;      // the second Box-Muller sample
  bool has_spare_ = false;
};

}  // namespace pneumarm::sim
