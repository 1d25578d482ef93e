#include "pneumarm/control/frozen_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

#include "pneumarm/control/loop_delay.hpp"
#include "pneumarm/control/low_pass_filter.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::control {
namespace {

// the plant's continuous state space: x = (y, dy, ddy), dddy = -a1 dy - a2 ddy + b0 u
struct PlantMatrices {
  Eigen::Matrix3d a;
  Eigen::Vector3d b;
};

PlantMatrices Continuous(const control::LinearModel& m) {
  PlantMatrices p;
  p.a << 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -m.a1, -m.a2;
  p.b << 0.0, 0.0, m.b0;
  return p;
}

// (e^{A t}, int_0^t e^{A s} ds B) from the exponential of [[A, B], [0, 0]] t
std::pair<Eigen::Matrix3d, Eigen::Vector3d> ZeroOrderHold(const PlantMatrices& p, double t_s) {
  Eigen::Matrix4d aug = Eigen::Matrix4d::Zero();
  aug.topLeftCorner<3, 3>() = p.a * t_s;
  aug.topRightCorner<3, 1>() = p.b * t_s;
  const Eigen::Matrix4d e = aug.exp();
  return {e.topLeftCorner<3, 3>(), e.topRightCorner<3, 1>()};
}

// one filter channel as it runs (Direct Form II transposed):
//   out = b0 in + z1;  z1' = b1 in - a1 out + z2;  z2' = b2 in - a2 out
struct FilterStep {
  double out, z1, z2;
};
FilterStep Filter(const control::LowPassFilter::Coefficients& c, double in, double z1, double z2) {
  const double out = c.b0 * in + z1;
  return {out, c.b1 * in - c.a1 * out + z2, c.b2 * in - c.a2 * out};
}

}  // namespace

FrozenLoopLayout LayoutOf(const FrozenLoop& loop) {
  if (!(loop.period_s > 0.0) || !std::isfinite(loop.period_s)) {
    throw InputError("frozen loop: the period must be > 0 s, got " +
                                std::to_string(loop.period_s));
  }
  if (!(loop.delay_s >= 0.0) || !(loop.delay_s <= 1000.0 * loop.period_s)) {
    throw InputError("frozen loop: the delay must be in [0, 1000 periods], got " +
                                std::to_string(loop.delay_s) + " s");
  }
  FrozenLoopLayout l;
  const control::DelaySplit d = control::SplitDelay(loop.delay_s, loop.period_s);
  l.delayed = d.periods + (d.phi_s > 0.0 ? 1 : 0);
  l.previous_position = l.commands + l.delayed;
  l.previous_velocity = l.previous_position + 1;
  l.velocity_filter = l.previous_velocity + 1;
  l.acceleration_filter = l.velocity_filter + 2;
  l.size = l.acceleration_filter + 2;
  return l;
}

Eigen::MatrixXd ClosedLoopMatrix(const FrozenLoop& loop) {
  const FrozenLoopLayout l = LayoutOf(loop);
  const double t = loop.period_s;
  // the filters exactly as the controller builds them (they check their settings)
  const auto vf = control::LowPassFilter(loop.velocity_filter, t).coefficients();
  const auto af = control::LowPassFilter(loop.acceleration_filter, t).coefficients();

  // delay d = n T + phi: over [kT, kT + phi) the plant holds u_{k-n-1}, then u_{k-n}
  const control::DelaySplit d = control::SplitDelay(loop.delay_s, t);
  const int n = d.periods;
  const double phi = d.phi_s;
  const PlantMatrices p = Continuous(loop.plant);
  const Eigen::Matrix3d phi_full = ZeroOrderHold(p, t).first;
  const auto late = ZeroOrderHold(p, t - phi);  // u_{k-n} over the last T - phi
  const Eigen::Vector3d gamma_late = late.second;
  // u_{k-n-1} over the first phi, then carried through the rest of the period
  const Eigen::Vector3d gamma_previous = late.first * ZeroOrderHold(p, phi).second;

  // the map is linear: its columns are the images of the unit states
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(l.size, l.size);
  for (int j = 0; j < l.size; ++j) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(l.size);
    x(j) = 1.0;
    Eigen::VectorXd next = Eigen::VectorXd::Zero(l.size);
    const double y = x(0);
    // the differentiator: backward differences, each low-passed
    const double raw_v = (y - x(l.previous_position)) / t;
    const FilterStep v = Filter(vf, raw_v, x(l.velocity_filter), x(l.velocity_filter + 1));
    const double raw_a = (v.out - x(l.previous_velocity)) / t;
    const FilterStep a = Filter(af, raw_a, x(l.acceleration_filter), x(l.acceleration_filter + 1));
    const double u = -(loop.gains.kp * y + loop.gains.kv * v.out + loop.gains.ka * a.out);
    // u_{k-i}: i = 0 is this sample's command, i >= 1 the held ones
    const auto command = [&](int i) { return i == 0 ? u : x(l.commands + i - 1); };
    Eigen::Vector3d plant = phi_full * x.segment<3>(l.plant) + gamma_late * command(n);
    if (phi > 0.0) plant += gamma_previous * command(n + 1);
    next.segment<3>(l.plant) = plant;
    for (int i = 1; i <= l.delayed; ++i) next(l.commands + i - 1) = command(i - 1);
    next(l.previous_position) = y;
    next(l.previous_velocity) = v.out;
    next(l.velocity_filter) = v.z1;
    next(l.velocity_filter + 1) = v.z2;
    next(l.acceleration_filter) = a.z1;
    next(l.acceleration_filter + 1) = a.z2;
    m.col(j) = next;
  }
  return m;
}

FrozenLoopPoles LoopPoles(const FrozenLoop& loop) {
  const Eigen::MatrixXd m = ClosedLoopMatrix(loop);
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(m, false);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error("frozen loop: the eigenvalue solver did not converge");
  }
  FrozenLoopPoles out;
  const Eigen::VectorXcd ev = solver.eigenvalues();
  out.z.assign(ev.data(), ev.data() + ev.size());
  std::complex<double> dominant = 0.0;
  for (const std::complex<double>& z : out.z) {
    const double r = std::abs(z);
    // the larger modulus; between a conjugate pair (equal to rounding) the upper one
    if (r > out.spectral_radius * (1.0 + 1e-12) ||
        (r >= out.spectral_radius * (1.0 - 1e-12) && z.imag() > dominant.imag())) {
      out.spectral_radius = std::max(r, out.spectral_radius);
      dominant = z;
    }
  }
  out.decay_rate_per_s = std::log(out.spectral_radius) / loop.period_s;
  out.dominant_s = std::log(dominant) / loop.period_s;
  const double mag = std::abs(out.dominant_s);
  out.dominant_damping = mag > 0.0 ? -out.dominant_s.real() / mag : 1.0;
  return out;
}

}  // namespace pneumarm::control
