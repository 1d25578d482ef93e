#include "pneumarm/pneumatics/chamber.hpp"

#include <algorithm>

#include "parameter_check.hpp"

namespace pneumarm::pneumatics {
namespace {

// the exponent of the compression and flow terms
double Exponent(const ThermoParams& p) {
  return p.model == ThermoModel::kEnergy ? p.heat_capacity_ratio : p.polytropic_exponent;
}

}  // namespace

void Validate(const ThermoParams& p) {
  detail::RequirePositive(p.gas_constant_j_per_kg_k, "thermodynamics", "gas_constant_j_per_kg_k");
  if (!(p.heat_capacity_ratio > 1.0 && p.heat_capacity_ratio <= 1.67)) {
    detail::Reject("thermodynamics", "heat_capacity_ratio", "a number in (1, 1.67]",
                   p.heat_capacity_ratio);
  }
  if (!(p.polytropic_exponent >= 1.0 && p.polytropic_exponent <= 1.67)) {
    detail::Reject("thermodynamics", "polytropic_exponent",
                   "a number in [1, 1.67] (1 isothermal, 1.4 adiabatic air)",
                   p.polytropic_exponent);
  }
  detail::RequirePositive(p.supply_temperature_k, "thermodynamics", "supply_temperature_k");
  detail::RequirePositive(p.wall_temperature_k, "thermodynamics", "wall_temperature_k");
  detail::RequireNonNegative(p.wall_heat_transfer_w_per_m2_k, "thermodynamics",
                             "wall_heat_transfer_w_per_m2_k");
  detail::RequirePositive(p.initial_pressure_pa, "thermodynamics", "initial_pressure_pa");
}

double AirMass_kg(const ThermoParams& p, double pressure_pa, double temperature_k,
                  double volume_m3) {
  return pressure_pa * volume_m3 / (p.gas_constant_j_per_kg_k * temperature_k);
}

double WallHeatFlow_w(const ThermoParams& p, double temperature_k, double wall_area_m2) {
  if (p.model != ThermoModel::kEnergy) return 0.0;
  return p.wall_heat_transfer_w_per_m2_k * wall_area_m2 * (p.wall_temperature_k - temperature_k);
}

ChamberRates ChamberDerivative(const ThermoParams& p, double pressure_pa, double temperature_k,
                               double volume_m3, double volume_rate_m3_per_s, double wall_area_m2,
                               const PortFlow& flow) {
  const double k = Exponent(p);
  const double r = p.gas_constant_j_per_kg_k;
  const double heat_w = WallHeatFlow_w(p, temperature_k, wall_area_m2);
  ChamberRates out;
  out.pressure_pa_per_s = k * r * flow.flow_temperature_kg_k_per_s / volume_m3 -
                          k * pressure_pa * volume_rate_m3_per_s / volume_m3 +
                          (k - 1.0) * heat_w / volume_m3;
  if (p.model == ThermoModel::kEnergy) {
    const double cv = r / (k - 1.0);
    const double cp = k * cv;
    out.temperature_k_per_s =
        r * temperature_k / (pressure_pa * volume_m3 * cv) *
        (cp * flow.flow_temperature_kg_k_per_s - cv * flow.mass_flow_kg_per_s * temperature_k -
         pressure_pa * volume_rate_m3_per_s + heat_w);
  }
  return out;
}

double AdvanceChamber(const ThermoParams& p, const PortFlow& flow, double volume_m3,
                      double volume_rate_m3_per_s, double end_volume_m3, double wall_area_m2,
                      double h_s, double* pressure_pa, double* temperature_k) {
  const double k = Exponent(p);
  const double r = p.gas_constant_j_per_kg_k;
  const double rate = ChamberDerivative(p, *pressure_pa, *temperature_k, volume_m3,
                                        volume_rate_m3_per_s, wall_area_m2, flow)
                          .pressure_pa_per_s;
  const double slope =
      k * r * flow.d_flow_temperature_d_p / volume_m3 - k * volume_rate_m3_per_s / volume_m3;
  // an expanding chamber has a positive slope; never let it amplify the step
  const double dp = h_s * rate / std::max(1.0 - h_s * slope, 0.5);
  const double mass_flow = flow.mass_flow_kg_per_s + flow.d_flow_d_p * dp;
  if (p.model == ThermoModel::kEnergy) {
    const double mass = AirMass_kg(p, *pressure_pa, *temperature_k, volume_m3);
    const double end_mass = mass + h_s * mass_flow;
    *pressure_pa += dp;
    *temperature_k = *pressure_pa * end_volume_m3 / (r * end_mass);
  } else {
    *pressure_pa += dp;
  }
  return mass_flow;
}

}  // namespace pneumarm::pneumatics
