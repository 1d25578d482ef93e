#include "pneumarm/spec/robot_profile.hpp"

#include "pneumarm/input_error.hpp"
#include "pneumarm/spec/yaml_reader.hpp"
#include "pneumarm/spec/yaml_writer.hpp"

namespace pneumarm::spec {

void Validate(const RobotProfile& p, const std::string& origin) {
  try {
    pneumatics::Validate(p.pneumatics);
  } catch (const InputError& e) {
    throw InputError(origin + ": " + e.what());
  }
}

RobotProfile ReadRobotProfile(config::YamlSection& root) {
  RobotProfile p;
  ReadInto(root, p);
  Validate(p, root.origin());
  return p;
}

RobotProfile ReadRobotProfile(const std::filesystem::path& file) {
  config::YamlSection root = config::YamlSection::LoadFile(file);
  return ReadRobotProfile(root);
}

std::string WriteRobotProfile(const RobotProfile& p, const std::vector<std::string>& header,
                              const std::map<std::string, std::string>& notes) {
  const std::string text = WriteYaml(p, header, notes);
  // what the reader would refuse is never written: every key within its range
  config::YamlSection back = config::YamlSection::LoadString(text, "the profile to be written");
  ReadRobotProfile(back);
  return text;
}

control::PlantModelParams Eq5Params(const pneumatics::ActuatorParams& p) {
  control::PlantModelParams e;
  e.temperature_k = p.thermo.supply_temperature_k;
  e.supply_pressure_pa = p.thermo.initial_pressure_pa;
  e.gas_constant_j_per_kg_k = p.thermo.gas_constant_j_per_kg_k;
  e.piston_area_m2 = p.cylinder.area_m2;
  e.heat_ratio = p.thermo.model == pneumatics::ThermoModel::kEnergy ? p.thermo.heat_capacity_ratio
                                                                    : p.thermo.polytropic_exponent;
  e.flow_gain_kg_per_s_v = p.valve.flow_gain_kg_per_s_v;
  e.cylinder_volume_m3 = p.cylinder.swept_volume_m3;
  e.viscous_friction_n_s_per_m = p.friction.viscous_n_s_per_m;
  return e;
}

control::PlantModelParams DesignModel(const RobotProfile& p) {
  if (!p.controller_design.present) return control::PlantModelParams{};
  control::PlantModelParams e = Eq5Params(p.pneumatics);
  e.flow_gain_kg_per_s_v = p.controller_design.flow_gain_kg_per_s_v;
  e.viscous_friction_n_s_per_m = p.controller_design.viscous_n_s_per_m;
  return e;
}

}  // namespace pneumarm::spec
