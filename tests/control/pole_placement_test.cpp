// pole placement: the paper's numbers and the closed loop having exactly the desired roots.

#include "pneumarm/control/pole_placement.hpp"
#include "pneumarm/input_error.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

namespace pneumarm::control {
namespace {

std::vector<std::complex<double>> Sorted(std::vector<std::complex<double>> v) {
  std::sort(v.begin(), v.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return v;
}

TEST(PolePlacement, PaperDampingFrequencyAndPoles) {
  const PoleSpec spec;
  const DominantPair pair = DesignDominantPair(spec);
  EXPECT_DOUBLE_EQ(pair.damping_ratio, 0.5);
  EXPECT_NEAR(pair.natural_frequency_rad_s, 5.71, 0.005);  // paper: 5,71 rad/s
  const Poles p = DesiredPoles(pair, spec.third_pole_ratio);
  EXPECT_NEAR(p[0].real(), -2.86, 0.005);  // paper: -2,86 +- 4,95i
  EXPECT_NEAR(p[0].imag(), 4.95, 0.005);
  EXPECT_EQ(p[1], std::conj(p[0]));
  EXPECT_NEAR(p[2].real(), -28.6, 0.05);  // paper: -28,6
  EXPECT_EQ(p[2].imag(), 0.0);
  // 2 % settling: the envelope exp(-zeta wn t) is 2 % near ts (4 vs ln 50 = 3.91)
  EXPECT_NEAR(std::exp(-pair.damping_ratio * pair.natural_frequency_rad_s * spec.settling_time_s),
              0.02, 0.002);
}

TEST(PolePlacement, OvershootAndDampingAreInverse) {
  EXPECT_NEAR(DampingRatioForOvershoot(0.20), 0.4559, 1e-4);
  EXPECT_NEAR(OvershootForDampingRatio(0.5), 0.1630, 1e-4);
  for (double zeta : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    EXPECT_NEAR(DampingRatioForOvershoot(OvershootForDampingRatio(zeta)), zeta, 1e-12);
  }
  // the paper's rounding to 0.5 respects the 20 % bound
  EXPECT_LE(OvershootForDampingRatio(PoleSpec{}.damping_ratio), PoleSpec{}.max_overshoot);
}

TEST(PolePlacement, OvershootOfASimulatedSecondOrderStep) {
  // integrate x'' = wn^2 (1 - x) - 2 zeta wn x' and compare its peak with the formula
  const double zeta = 0.5, wn = 5.71, dt = 1e-5;
  double x = 0.0, v = 0.0, peak = 0.0;
  for (int i = 0; i < 200000; ++i) {
    // semi-implicit Euler
    v += dt * (wn * wn * (1.0 - x) - 2.0 * zeta * wn * v);
    x += dt * v;
    peak = std::max(peak, x);
  }
  EXPECT_NEAR(peak - 1.0, OvershootForDampingRatio(zeta), 1e-4);
}

TEST(PolePlacement, CoefficientsAreThoseOfTheProductOfRoots) {
  const Poles p = DesiredPoles(DesignDominantPair(PoleSpec{}), 10.0);
  const DesiredCoefficients c = CoefficientsFromPoles(p);
  for (const auto& root : p) {
    const std::complex<double> value = root * root * root + c.a2d * root * root + c.a1d * root + c.a0d;
    EXPECT_NEAR(std::abs(value), 0.0, 1e-9 * c.a0d);
  }
}

TEST(PolePlacement, ClosedLoopHasTheDesiredRootsAtSeveralMasses) {
  const PlantModelParams plant;
  const PoleSpec spec;
  const DesiredCoefficients desired = DesignCoefficients(spec);
  const Poles poles = DesiredPoles(DesignDominantPair(spec), spec.third_pole_ratio);
  const auto wanted = Sorted({poles.begin(), poles.end()});
  for (double m : {40.0, 86.5, 134.0, 180.5, 400.0}) {
    const LinearModel model = Eq5(plant, m);
    const PvaGains g = GainsFromModel(model, desired);
    // state space of G(s) in phase variables x = [y, y', y''] with regulation
    // u = -(kp y + kv y' + ka y''): closed-loop matrix A - B K
    Eigen::Matrix3d a;
    a << 0, 1, 0, 0, 0, 1, 0, -model.a1, -model.a2;
    const Eigen::Vector3d b(0, 0, model.b0);
    const Eigen::RowVector3d k(g.kp, g.kv, g.ka);
    const Eigen::Matrix3d closed = a - b * k;
    const Eigen::VectorXcd eig = closed.eigenvalues();
    const auto got = Sorted({eig.data(), eig.data() + 3});
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(std::abs(got[i] - wanted[i]), 0.0, 1e-9) << "mass " << m << " root " << i;
    }
    // eq. 7 coefficients equal the desired ones
    EXPECT_NEAR(model.b0 * g.ka + model.a2, desired.a2d, 1e-10);
    EXPECT_NEAR(model.b0 * g.kv + model.a1, desired.a1d, 1e-9);
    EXPECT_NEAR(model.b0 * g.kp, desired.a0d, 1e-9);
  }
}

TEST(PolePlacement, GainsAt134Kg) {
  const PvaGains g = GainsFromModel(Eq5(PlantModelParams{}, 134.0), DesignCoefficients(PoleSpec{}));
  EXPECT_NEAR(g.kp, 17.9, 0.1);  // DESIGN.md: kp = 17.9 V/m at 134 kg
  EXPECT_GT(g.kv, 0.0);
  EXPECT_GT(g.ka, 0.0);
  // kp scales with the mass (b0 ~ 1/m)
  const PvaGains g2 = GainsFromModel(Eq5(PlantModelParams{}, 268.0), DesignCoefficients(PoleSpec{}));
  EXPECT_NEAR(g2.kp / g.kp, 2.0, 1e-12);
}

TEST(PolePlacement, RejectsInconsistentSpecs) {
  PoleSpec low_damping;
  low_damping.damping_ratio = 0.4;  // 25 % overshoot > 20 %
  EXPECT_THROW(DesignDominantPair(low_damping), InputError);
  PoleSpec no_time;
  no_time.settling_time_s = 0.0;
  EXPECT_THROW(DesignDominantPair(no_time), InputError);
  PoleSpec not_dominant;
  not_dominant.third_pole_ratio = 0.5;
  EXPECT_THROW(DesignDominantPair(not_dominant), InputError);
  EXPECT_THROW(DampingRatioForOvershoot(0.0), InputError);
}

TEST(PolePlacement, TheDesignAtOneMassPlacesThePolesOfTheClosedLoop) {
  const PoleSpec spec;
  const PvaDesign d = DesignAtMass(spec, PlantModelParams{}, 134.0);
  EXPECT_EQ(d.model.b0, Eq5(PlantModelParams{}, 134.0).b0);
  EXPECT_NEAR(d.gains.kp, 17.9, 0.1);  // DESIGN.md: k_p = 17.9 V/m at 134 kg (rounded)
  // eq. 7's closed-loop polynomial vanishes at each desired pole
  for (const std::complex<double>& p : d.poles) {
    const std::complex<double> c = p * p * p + (d.model.b0 * d.gains.ka + d.model.a2) * p * p +
                                   (d.model.b0 * d.gains.kv + d.model.a1) * p +
                                   d.model.b0 * d.gains.kp;
    EXPECT_LT(std::abs(c), 1e-9 * std::pow(std::abs(p), 3)) << p;
  }
  EXPECT_THROW(DesignAtMass(spec, PlantModelParams{}, 0.5), InputError);
  EXPECT_THROW(DesignAtMass(spec, PlantModelParams{}, std::nan("")), InputError);
  EXPECT_NO_THROW(DesignAtMass(spec, PlantModelParams{}, kMaxDesignMass_kg));
}

}  // namespace
}  // namespace pneumarm::control
