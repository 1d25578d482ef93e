#include "pneumarm/control/plant_model.hpp"

namespace pneumarm::control {

LinearModel Eq5(const PlantModelParams& p, double mass_kg) noexcept {
  const double mass_volume = mass_kg * p.cylinder_volume_m3;
  LinearModel model;
  model.b0 = 4.0 * p.piston_area_m2 * p.heat_ratio * p.gas_constant_j_per_kg_k *
             p.temperature_k * p.flow_gain_kg_per_s_v / mass_volume;
  model.a1 = 4.0 * p.heat_ratio * p.piston_area_m2 * p.piston_area_m2 *
             p.supply_pressure_pa / mass_volume;
  model.a2 = p.viscous_friction_n_s_per_m / mass_kg;
  return model;
}

}  // namespace pneumarm::control
