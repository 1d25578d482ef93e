#include "pneumarm/pneumatics/friction.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "parameter_check.hpp"

namespace pneumarm::pneumatics {

void Validate(const FrictionParams& p) {
  detail::RequireNonNegative(p.viscous_n_s_per_m, "friction", "viscous_n_s_per_m");
  if (!(p.pressure_coefficient_n_per_pa >= 0.0 && p.pressure_coefficient_n_per_pa <= 1.0e-3)) {
    detail::Reject("friction", "pressure_coefficient_n_per_pa",
                   "a rise in [0, 1e-3] N/Pa (1e-3: 1000 N at 10 bar)",
                   p.pressure_coefficient_n_per_pa);
  }
  if (p.model == FrictionModel::kViscous) return;
  detail::RequireNonNegative(p.coulomb_n, "friction", "coulomb_n");
  if (!(p.static_n >= p.coulomb_n) || !std::isfinite(p.static_n)) {
    detail::Reject("friction", "static_n", "a breakaway force >= coulomb_n", p.static_n);
  }
  detail::RequirePositive(p.stribeck_velocity_m_per_s, "friction", "stribeck_velocity_m_per_s");
  if (!(p.stribeck_exponent >= kMinStribeckExponent && p.stribeck_exponent <= kMaxStribeckExponent)) {
    std::ostringstream range;
    range << "an exponent in [" << kMinStribeckExponent << ", " << kMaxStribeckExponent << "]";
    detail::Reject("friction", "stribeck_exponent", range.str(), p.stribeck_exponent);
  }
  if (p.model == FrictionModel::kLuGre) {
    detail::RequirePositive(p.bristle_stiffness_n_per_m, "friction", "bristle_stiffness_n_per_m");
    detail::RequireNonNegative(p.bristle_damping_n_s_per_m, "friction",
                               "bristle_damping_n_s_per_m");
    detail::RequireNonNegative(p.bristle_damping_velocity_m_per_s, "friction",
                               "bristle_damping_velocity_m_per_s");
    if (!(p.coulomb_n > 0.0)) {
      detail::Reject("friction", "coulomb_n", "a positive force for LuGre", p.coulomb_n);
    }
  } else {
    detail::RequirePositive(p.smoothing_velocity_m_per_s, "friction", "smoothing_velocity_m_per_s");
  }
}

double StribeckCurve_n(const FrictionParams& p, double velocity_m_per_s) {
  const double x = velocity_m_per_s / p.stribeck_velocity_m_per_s;
  // the Gaussian by its product: the default's curve to the bit as before the exponent
  const double decay = p.stribeck_exponent == 2.0 ? x * x
                                                  : std::pow(std::fabs(x), p.stribeck_exponent);
  return p.coulomb_n + (p.static_n - p.coulomb_n) * std::exp(-decay);
}

double SteadySlidingFriction_n(const FrictionParams& p, double velocity_m_per_s) {
  const double v = velocity_m_per_s;
  const double dry = v > 0.0 ? StribeckCurve_n(p, v) : (v < 0.0 ? -StribeckCurve_n(p, v) : 0.0);
  return (p.model == FrictionModel::kViscous ? 0.0 : dry) + p.viscous_n_s_per_m * v;
}

double BristleRate_m_per_s(const FrictionParams& p, double bristle_m, double velocity_m_per_s) {
  if (p.model != FrictionModel::kLuGre) return 0.0;
  const double v = velocity_m_per_s;
  return v - p.bristle_stiffness_n_per_m * std::fabs(v) * bristle_m / StribeckCurve_n(p, v);
}

double BristleDamping_n_s_per_m(const FrictionParams& p, double velocity_m_per_s) {
  if (!(p.bristle_damping_velocity_m_per_s > 0.0)) return p.bristle_damping_n_s_per_m;
  const double x = velocity_m_per_s / p.bristle_damping_velocity_m_per_s;
  return p.bristle_damping_n_s_per_m * std::exp(-x * x);
}

double FrictionForce_n(const FrictionParams& p, double bristle_m, double velocity_m_per_s) {
  const double v = velocity_m_per_s;
  const double viscous = p.viscous_n_s_per_m * v;
  switch (p.model) {
    case FrictionModel::kViscous:
      return viscous;
    case FrictionModel::kLuGre:
      return p.bristle_stiffness_n_per_m * bristle_m +
             BristleDamping_n_s_per_m(p, v) * BristleRate_m_per_s(p, bristle_m, v) + viscous;
    case FrictionModel::kStribeck:
      return StribeckCurve_n(p, v) * std::tanh(v / p.smoothing_velocity_m_per_s) + viscous;
  }
  return viscous;
}

double AdvanceBristle(const FrictionParams& p, double bristle_m, double velocity_m_per_s,
                      double h_s) {
  if (p.model != FrictionModel::kLuGre) return 0.0;
  return AdvanceBristleAt(bristle_m, velocity_m_per_s, h_s,
                          BristleDecay_per_s(p, velocity_m_per_s));
}

double BristleDecay_per_s(const FrictionParams& p, double velocity_m_per_s) {
  const double v = velocity_m_per_s;
  return p.bristle_stiffness_n_per_m * std::fabs(v) / StribeckCurve_n(p, v);
}

double ShiftBristle(const FrictionParams& p, double bristle_m, double velocity_m_per_s,
                    double dy_m) {
  if (p.model != FrictionModel::kLuGre) return 0.0;
  const double v = velocity_m_per_s;
  const double along = v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
  const double z = bristle_m + dy_m * (1.0 - p.bristle_stiffness_n_per_m * along * bristle_m /
                                                 StribeckCurve_n(p, v));
  const double bound_m = std::max(p.static_n, p.coulomb_n) / p.bristle_stiffness_n_per_m;
  return std::clamp(z, -bound_m, bound_m);
}

}  // namespace pneumarm::pneumatics
