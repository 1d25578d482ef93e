#pragma once
// The linear plant of eq. 4-5 in closed loop with a sampled controller, for the control
// tests: x = [y, y', y''] integrated by RK4 under a zero-order hold of the command.

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "pneumarm/control/controller.hpp"
#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/control/pva_controller.hpp"
#include "pneumarm/control/trajectory.hpp"

namespace pneumarm::testing {

// a law's shared settings for this plant: the defaults, with no dead-zone inverse (the
// linear plant has no dead zone)
inline control::PvaConfig LinearPlantBase() {
  control::PvaConfig base;
  base.dead_zone.dead_zone_estimate_v = 0.0;
  return base;
}

// the plant at `mass_kg` under `controller`, tracking `reference` from y0_m at rest;
// returns the error history y_d - y [m], one entry per control period
inline Eigen::VectorXd SimulateLinearLoop(control::Controller& controller, double mass_kg,
                                          double duration_s,
                                          const control::Trajectory& reference, double y0_m) {
  const control::LinearModel plant = control::Eq5(control::PlantModelParams{}, mass_kg);
  const double period = controller.period_s();
  const int substeps = 10;
  const double h = period / substeps;
  const int n = static_cast<int>(duration_s / period);
  Eigen::Vector3d x(y0_m, 0.0, 0.0);
  Eigen::VectorXd error(n);
  auto f = [&](const Eigen::Vector3d& s, double u) {
    return Eigen::Vector3d(s(1), s(2), -plant.a1 * s(1) - plant.a2 * s(2) + plant.b0 * u);
  };
  for (int k = 0; k < n; ++k) {
    const double t = k * period;
    const control::TrajectoryPoint r = reference.Sample(t);
    error(k) = r.position - x(0);
    // the chambers' pressures that give the linear model's force m y'' + C_f y' about
    // the model's P0 (the force loops read them)
    const double force_n = mass_kg * x(2) + plant.a2 * mass_kg * x(1);
    const double p0 = control::PlantModelParams{}.supply_pressure_pa;
    const double half_dp = force_n / (2.0 * control::PlantModelParams{}.piston_area_m2);
    const double u = controller.Step({t, x(0), r.position, r.velocity, r.acceleration, mass_kg,
                                      p0 + half_dp, p0 - half_dp});
    for (int i = 0; i < substeps; ++i) {  // RK4
      const Eigen::Vector3d k1 = f(x, u), k2 = f(x + 0.5 * h * k1, u),
                            k3 = f(x + 0.5 * h * k2, u), k4 = f(x + h * k3, u);
      x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  return error;
}

// the eigenvalues of eq. 5's state matrix at `model` closed by u = -(kp y + kv y' + ka y'')
inline Eigen::Vector3cd ClosedLoopPoles(const control::LinearModel& model,
                                        const control::FeedbackGains& g) {
  Eigen::Matrix3d a;
  a << 0, 1, 0, 0, 0, 1, 0, -model.a1, -model.a2;
  const Eigen::Vector3d b(0, 0, model.b0);
  const Eigen::RowVector3d k(g.kp_v_per_m, g.kv_v_s_per_m, g.ka_v_s2_per_m);
  const Eigen::Matrix3d closed = a - b * k;
  return closed.eigenvalues();
}

// the largest distance of a sampled loop's error history `error` (y_d - y [m], one entry
// a `period_s`, regulating to 0 from y0_m at rest) from the continuous loop
// y''' + c2 y'' + c1 y' + c0 y = 0 from the same start, integrated by RK4 (ten steps a
// period) [m]
inline double WorstDistanceFromContinuousLoop(const Eigen::VectorXd& error, double y0_m,
                                              double c0, double c1, double c2,
                                              double period_s) {
  Eigen::Vector3d x(y0_m, 0, 0);
  const auto f = [&](const Eigen::Vector3d& s) {
    return Eigen::Vector3d(s(1), s(2), -c0 * s(0) - c1 * s(1) - c2 * s(2));
  };
  double worst = 0.0;
  for (int k = 0; k < error.size(); ++k) {
    worst = std::max(worst, std::abs(error(k) + x(0)));
    const double h = period_s / 10;
    for (int i = 0; i < 10; ++i) {
      const Eigen::Vector3d k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                            k4 = f(x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  return worst;
}

}  // namespace pneumarm::testing
