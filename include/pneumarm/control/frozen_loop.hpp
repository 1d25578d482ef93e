#pragma once
// The PVA loop frozen in time and linearised, in discrete time at the control period:
// the third-order plant of eq. 4, G(s) = b0 / (s^3 + a2 s^2 + a1 s), discretised with a
// zero-order hold (matrix exponential) and a transport delay d of the valve command
// (d = n T + phi, 0 <= phi < T: the command of sample k reaches the plant at k T + d,
// so over a period the plant sees two commands, split at phi); the controller as it
// runs (control/pva_controller.hpp): backward differences of the sampled position at
// the period, each through its low-pass (control/low_pass_filter.hpp), and
//   u_k = -(kp y_k + kv v_k + ka a_k)
// (a constant reference shifts y only: the plant is type 1). The valve's dead zone and
// its inverse, the saturation, sensor quantisation and noise are left out: the driver
// cancels the dead zone outside a 0.01 V band, and the rest is not linear.
//
// The closed loop is X_{k+1} = M X_k with X = [plant (y, dy, ddy) | delayed commands
// u_{k-1} .. u_{k-N} | y_{k-1} | v_{k-1} | velocity filter (2) | acceleration filter
// (2)], N = ceil(d / T). Its eigenvalues are the poles; spectral radius < 1 is stable.

#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "pneumarm/control/differentiator.hpp"
#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/control/pole_placement.hpp"

namespace pneumarm::control {

// one frozen operating point: the true plant, the gains the controller uses, timing
struct FrozenLoop {
  control::LinearModel plant;  // the true plant's b0, a1, a2 (eq. 5 at the true values)
  control::PvaGains gains;     // what the controller designed (eq. 12 at its estimates)
  double period_s = 1.8e-3;    // control period T [s]
  double delay_s = 0.0;        // loop delay d of the valve command [s], >= 0
  // the velocity and acceleration filters (their period is period_s)
  control::LowPassConfig velocity_filter;
  control::LowPassConfig acceleration_filter;
};

// where the states sit in X
struct FrozenLoopLayout {
  int plant = 0;                // y [m], dy [m/s], ddy [m/s^2]: 3 states
  int commands = 3;             // u_{k-1} .. u_{k-delayed} [V]
  int delayed = 0;              // N, the delayed commands held
  int previous_position = 0;    // y_{k-1} [m]
  int previous_velocity = 0;    // v_{k-1} [m/s]
  int velocity_filter = 0;      // 2 states of its Direct Form II transposed
  int acceleration_filter = 0;  // 2 states
  int size = 0;                 // dimension of X
};

// the poles of the loop and what they say
struct FrozenLoopPoles {
  std::vector<std::complex<double>> z;  // eigenvalues of M [-]
  double spectral_radius = 0.0;         // max |z| [-]; < 1: stable
  // the dominant pole (largest |z|, upper half plane of a pair) as s = ln(z) / T [1/s]
  std::complex<double> dominant_s;
  double dominant_damping = 0.0;  // -Re(s) / |s| of it [-]; < 0: unstable
  double decay_rate_per_s = 0.0;  // ln(spectral radius) / T [1/s]; < 0: stable
};

// the state layout for `loop`; throws InputError for a period that is not
// > 0, a delay < 0 or above 1000 periods, or a filter the controller would refuse
FrozenLoopLayout LayoutOf(const FrozenLoop& loop);

// M of X_{k+1} = M X_k (throws as LayoutOf)
Eigen::MatrixXd ClosedLoopMatrix(const FrozenLoop& loop);

// the eigenvalues of ClosedLoopMatrix (Eigen's EigenSolver) and their summary
FrozenLoopPoles LoopPoles(const FrozenLoop& loop);

}  // namespace pneumarm::control
