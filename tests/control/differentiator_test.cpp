// backward-difference differentiator: exact on polynomials, filter gains, noise.

#include "pneumarm/control/differentiator.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace pneumarm::control {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kT = 1.8e-3;  // period [s]

TEST(Differentiator, ExactOnAQuadraticAndACubic) {
  Differentiator d(DifferentiatorConfig{});
  // y = 0.1 + 0.2 t - 0.7 t^2 + 0.4 t^3
  auto y = [](double t) { return 0.1 + 0.2 * t - 0.7 * t * t + 0.4 * t * t * t; };
  auto acc = [](double t) { return -1.4 + 2.4 * t; };
  for (int k = 0; k < 2000; ++k) {
    const double t = 0.5 + k * kT;
    const DerivativeEstimate e = d.Step(y(t));
    if (k == 0) {
      // the first sample: the starting position, at rest
      EXPECT_EQ(e.velocity, 0.0);
      EXPECT_EQ(e.acceleration, 0.0);
      continue;
    }
    if (k == 1) {
      // the first difference, from rest (a run starts at rest; this signal does not)
      EXPECT_NEAR(e.acceleration, e.velocity / kT, 1e-9);
      continue;
    }
    // second backward difference of a cubic: y'' at t - T exactly
    EXPECT_NEAR(e.acceleration, acc(t - kT), 1e-7) << k;
  }
  // first backward difference of a quadratic: y' at t - T/2 exactly
  Differentiator q(DifferentiatorConfig{});
  for (int k = 0; k < 2000; ++k) {
    const double t = k * kT;
    const DerivativeEstimate e = q.Step(0.3 + 0.05 * t - 0.2 * t * t);
    if (k >= 1) {
      EXPECT_NEAR(e.velocity, 0.05 - 0.4 * (t - kT / 2), 1e-11) << k;
    }
    if (k >= 2) {
      EXPECT_NEAR(e.acceleration, -0.4, 1e-8) << k;
    }
  }
}

TEST(Differentiator, FilteredRampGivesItsSlope) {
  DifferentiatorConfig config;
  config.velocity_filter = {LowPassOrder::kButterworth2, 20.0};
  config.acceleration_filter = {LowPassOrder::kFirst, 10.0};
  Differentiator d(config);
  DerivativeEstimate e;
  for (int k = 0; k < 5000; ++k) e = d.Step(0.1 + 0.03 * k * kT);
  // the filters start at rest: their start-up transient has long died out
  EXPECT_NEAR(e.velocity, 0.03, 1e-14);
  EXPECT_NEAR(e.acceleration, 0.0, 1e-12);
}

TEST(Differentiator, VelocityGainAtTheFilterCutoff) {
  // y = sin(w t) at the cutoff: |v| = w * difference gain * 1/sqrt(2)
  const double fc = 15.0, w = 2 * kPi * fc;
  DifferentiatorConfig config;
  config.velocity_filter = {LowPassOrder::kButterworth2, fc};
  Differentiator d(config);
  const int settle = 5000, fit = 20000;
  Eigen::MatrixXd basis(fit, 2);
  Eigen::VectorXd v(fit);
  for (int k = 0; k < settle + fit; ++k) {
    const double t = k * kT;
    const DerivativeEstimate e = d.Step(std::sin(w * t));
    if (k < settle) continue;
    v(k - settle) = e.velocity;
    basis(k - settle, 0) = std::sin(w * t);
    basis(k - settle, 1) = std::cos(w * t);
  }
  const double amplitude = basis.colPivHouseholderQr().solve(v).norm();
  const double difference_gain = 2.0 * std::sin(w * kT / 2) / (w * kT);
  EXPECT_NEAR(amplitude / (w * difference_gain), 1.0 / std::sqrt(2.0), 1e-12);
}

TEST(Differentiator, FilteredNoiseMatchesTheImpulseResponse) {
  // white position noise sigma: var(v) = sigma^2 / T^2 * sum_k (h_k - h_{k-1})^2
  const double sigma = 1e-4;
  const LowPassConfig lp{LowPassOrder::kButterworth2, 25.0};
  LowPassFilter impulse(lp, kT);
  impulse.Reset(0.0);
  double previous = 0.0, sum = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double h = impulse.Step(k == 0 ? 1.0 : 0.0);
    sum += (h - previous) * (h - previous);
    previous = h;
  }
  DifferentiatorConfig config;
  config.velocity_filter = lp;
  Differentiator d(config);
  std::mt19937 rng(2024);
  std::normal_distribution<double> noise(0.0, sigma);
  const int n = 200000;
  double sum_v2 = 0.0;
  for (int k = 0; k < n + 1000; ++k) {
    const double v = d.Step(noise(rng)).velocity;
    if (k >= 1000) sum_v2 += v * v;
  }
  const double predicted_rms = sigma / kT * std::sqrt(sum);
  // 200000 correlated samples: observed 0.3 % off, the statistical error
  EXPECT_NEAR(std::sqrt(sum_v2 / n) / predicted_rms, 1.0, 0.03);
  // and the filter does cut it well below the raw sqrt(2) sigma / T
  EXPECT_LT(predicted_rms, 0.2 * std::sqrt(2.0) * sigma / kT);
}

TEST(Differentiator, ResetForgetsTheHistory) {
  Differentiator d(DifferentiatorConfig{});
  for (int k = 0; k < 10; ++k) d.Step(k * 1e-3);
  EXPECT_NE(d.estimate().velocity, 0.0);
  d.Reset();
  EXPECT_EQ(d.estimate().velocity, 0.0);
  const DerivativeEstimate e = d.Step(5.0);  // a jump from the old history is not seen
  EXPECT_EQ(e.velocity, 0.0);
  EXPECT_EQ(e.acceleration, 0.0);
}

TEST(Differentiator, StartsAtRestOnTheFirstSampleAsIfAtRestForEver) {
  // the shipped configuration (a 25 Hz Butterworth on the acceleration) and one 5 um
  // sensor step, the position's resolution: right after Reset, and after 200 samples
  // at rest. Started from the measured state (the first position, at rest), the two
  // responses are the same; started on the first raw differences, the acceleration
  // filter took the step's raw second difference, 5 um / T^2 = 1.5 m/s^2, unfiltered
  DifferentiatorConfig config;
  config.acceleration_filter = {LowPassOrder::kButterworth2, 25.0};
  const double y0_m = 0.225, step_m = 5e-6;
  const auto response = [&](int at_rest) {
    Differentiator d(config);
    std::vector<DerivativeEstimate> out;
    for (int k = 0; k <= at_rest + 40; ++k) {
      const DerivativeEstimate e = d.Step(k <= at_rest ? y0_m : y0_m + step_m);
      if (k >= at_rest) out.push_back(e);
    }
    return out;
  };
  const std::vector<DerivativeEstimate> start = response(0);
  const std::vector<DerivativeEstimate> later = response(200);
  ASSERT_EQ(start.size(), later.size());
  double peak = 0.0;
  for (std::size_t k = 0; k < start.size(); ++k) {
    EXPECT_NEAR(start[k].velocity, later[k].velocity, 1e-12) << "sample " << k;
    EXPECT_NEAR(start[k].acceleration, later[k].acceleration, 1e-9) << "sample " << k;
    peak = std::max(peak, std::fabs(start[k].acceleration));
  }
  // the filter keeps the step's second difference well below its raw 1.5 m/s^2
  EXPECT_LT(peak, 0.2 * step_m / (kT * kT));
}

}  // namespace
}  // namespace pneumarm::control
