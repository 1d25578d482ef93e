// eq. 5 against the physics it linearises and against Table 1 numbers.

#include "pneumarm/control/plant_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <complex>
#include <vector>

namespace pneumarm::control {
namespace {

// the linearised cylinder around mid-stroke, each chamber V/2 at P0, states
// x = [y, v, dp] with dp = p1 - p2:
//   m dv/dt = A dp - C_f v,
//   d(dp)/dt = 2 (r R T k_q u - r P0 A v) / (V/2)
struct PhysicalStateSpace {
  Eigen::Matrix3d a;
  Eigen::Vector3d b;
};

PhysicalStateSpace Linearised(const PlantModelParams& p, double m) {
  const double half_volume = 0.5 * p.cylinder_volume_m3;
  PhysicalStateSpace ss;
  ss.a << 0, 1, 0,
      0, -p.viscous_friction_n_s_per_m / m, p.piston_area_m2 / m,
      0, -2.0 * p.heat_ratio * p.supply_pressure_pa * p.piston_area_m2 / half_volume, 0;
  ss.b << 0, 0,
      2.0 * p.heat_ratio * p.gas_constant_j_per_kg_k * p.temperature_k *
          p.flow_gain_kg_per_s_v / half_volume;
  return ss;
}

std::vector<std::complex<double>> Sorted(Eigen::VectorXcd v) {
  std::vector<std::complex<double>> out(v.data(), v.data() + v.size());
  std::sort(out.begin(), out.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return out;
}

TEST(PlantModel, MatchesTheLinearisedCylinderAtSeveralMasses) {
  const PlantModelParams params;
  for (double m : {86.5, 134.0, 180.5, 20.0}) {
    const LinearModel model = Eq5(params, m);
    const PhysicalStateSpace ss = Linearised(params, m);
    // the first Markov parameter C A^2 B of y is the high-frequency gain b0
    const Eigen::RowVector3d c(1, 0, 0);
    EXPECT_NEAR((c * ss.a * ss.a * ss.b)(0), model.b0, 1e-12 * model.b0) << m;
    EXPECT_NEAR((c * ss.b)(0), 0.0, 1e-15);
    EXPECT_NEAR((c * ss.a * ss.b)(0), 0.0, 1e-15);
    // the poles: roots of s^3 + a2 s^2 + a1 s
    Eigen::Matrix3d companion;
    companion << 0, 1, 0, 0, 0, 1, 0, -model.a1, -model.a2;
    const auto physical = Sorted(ss.a.eigenvalues());
    const auto modelled = Sorted(companion.eigenvalues());
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(std::abs(physical[i] - modelled[i]), 0.0, 1e-9) << m << " pole " << i;
    }
  }
}

TEST(PlantModel, Table1NumbersAt134Kg) {
  // hand evaluation of eq. 5 with Table 1
  const LinearModel model = Eq5(PlantModelParams{}, 134.0);
  EXPECT_NEAR(model.b0, 4 * 8.04e-4 * 1.4 * 286.9 * 293.15 * 6.7e-3 / (134 * 3.62e-4), 1e-9);
  EXPECT_NEAR(model.b0, 52.30, 0.01);
  EXPECT_NEAR(model.a1, 28.73, 0.01);
  EXPECT_NEAR(model.a2, 266.55 / 134.0, 1e-12);
}

TEST(PlantModel, CoefficientsScaleAsOneOverMass) {
  const PlantModelParams params;
  const LinearModel m1 = Eq5(params, 100.0);
  const LinearModel m2 = Eq5(params, 200.0);
  EXPECT_NEAR(m1.b0 / m2.b0, 2.0, 1e-12);
  EXPECT_NEAR(m1.a1 / m2.a1, 2.0, 1e-12);
  EXPECT_NEAR(m1.a2 / m2.a2, 2.0, 1e-12);
}

}  // namespace
}  // namespace pneumarm::control
