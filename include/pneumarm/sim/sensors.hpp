#pragma once
// The first joint's sensors: the magnetostrictive piston position sensor and the two
// chamber pressure transducers, each with seeded Gaussian noise and quantisation.
// Deterministic: the same parameters and seeds give the same readings everywhere.

#include <cstdint>
#include <random>

namespace pneumarm::sim {

// sensor parameters (robot.yaml `sensors:`); all are assumptions, see config/robot.yaml
struct SensorParams {
  // position resolution (quantisation step) [m], 0 for none
  double position_resolution_m = 5.0e-6;
  // position noise standard deviation [m]
  double position_noise_std_m = 2.0e-6;
  // pressure quantisation step [Pa], 0 for none
  double pressure_resolution_pa = 250.0;
  // pressure noise standard deviation [Pa]
  double pressure_noise_std_pa = 500.0;
  // seed of the noise stream, combined with the run's seed
  std::uint64_t seed = 1;
};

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
