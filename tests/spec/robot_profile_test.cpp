#include "pneumarm/spec/robot_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "pneumarm/input_error.hpp"
#include "pneumarm/spec/field_paths.hpp"

namespace pneumarm::spec {
namespace {

const std::string kDesign = std::string(PNEUMARM_SOURCE_DIR) + "/config/robot.yaml";
const std::string kRig = std::string(PNEUMARM_SOURCE_DIR) + "/config/robot_rig.yaml";

RobotProfile FromText(const std::string& text) {
  config::YamlSection root = config::YamlSection::LoadString(text, "profile.yaml");
  return ReadRobotProfile(root);
}

std::string ErrorOf(const std::string& text) {
  try {
    FromText(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotProfile, ShippedProfilesWriteReadWriteByteIdentical) {
  for (const std::string& file : {kDesign, kRig}) {
    const RobotProfile read = ReadRobotProfile(file);
    const std::string first = WriteRobotProfile(read, {"written by a test"});
    const RobotProfile back = FromText(first);
    const std::string second = WriteRobotProfile(back, {"written by a test"});
    EXPECT_EQ(first, second) << file;
  }
}

TEST(RobotProfile, WrittenNumbersReadBackExactly) {
  RobotProfile p = ReadRobotProfile(kRig);
  p.pneumatics.valve.sonic_conductance_m3_per_s_pa = 5.911e-8 * (1.0 + 1.0 / 3.0);
  p.pneumatics.friction.coulomb_n = std::nextafter(10.0, 9.0);
  p.pneumatics.loop_delay_s = 9.58e-3 / 7.0;
  const RobotProfile back = FromText(WriteRobotProfile(p, {}));
  EXPECT_EQ(back.pneumatics.valve.sonic_conductance_m3_per_s_pa,
            p.pneumatics.valve.sonic_conductance_m3_per_s_pa);
  EXPECT_EQ(back.pneumatics.friction.coulomb_n, p.pneumatics.friction.coulomb_n);
  EXPECT_EQ(back.pneumatics.loop_delay_s, p.pneumatics.loop_delay_s);
  EXPECT_EQ(back.belt.model, p.belt.model);
  EXPECT_EQ(back.controller_design.present, p.controller_design.present);
}

TEST(RobotProfile, TheControllerDesignSectionIsWrittenOnlyWhenPresent) {
  RobotProfile p = ReadRobotProfile(kDesign);
  EXPECT_FALSE(p.controller_design.present);
  EXPECT_EQ(WriteRobotProfile(p, {}).find("controller_design"), std::string::npos);
  p.controller_design.present = true;
  p.controller_design.flow_gain_kg_per_s_v = 7.1e-3;
  const RobotProfile back = FromText(WriteRobotProfile(p, {}));
  EXPECT_TRUE(back.controller_design.present);
  EXPECT_EQ(back.controller_design.flow_gain_kg_per_s_v, 7.1e-3);
  EXPECT_EQ(DesignModel(back).flow_gain_kg_per_s_v, 7.1e-3);
  // the rest of the design model is eq. 5 of the actuator
  EXPECT_EQ(DesignModel(back).piston_area_m2, back.pneumatics.cylinder.area_m2);
}

TEST(RobotProfile, ValuesNoRigHasAreRefusedNamingFileKeyAndRange) {
  const std::string base = "sensors: {}\npneumatics:\n";
  const std::string dead = ErrorOf(base + "  cylinder:\n    dead_volume_a_m3: 1e300\n");
  EXPECT_NE(dead.find("profile.yaml: pneumatics.cylinder.dead_volume_a_m3: expected a number in "
                      "[1e-08, 0.01] m^3"),
            std::string::npos)
      << dead;
  EXPECT_NE(dead.find("(line 4)"), std::string::npos) << dead;
  EXPECT_NE(ErrorOf(base + "  thermodynamics:\n    initial_pressure_pa: 1e-300\n")
                .find("thermodynamics.initial_pressure_pa"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "  friction:\n    static_n: 1e300\n").find("friction.static_n"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "  friction:\n    bristle_stiffness_n_per_m: 1e300\n")
                .find("bristle_stiffness_n_per_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf("pneumatics: {}\nsensors:\n  position_noise_std_m: 1e300\n")
                .find("sensors.position_noise_std_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "  valve:\n    supply_pressure_pa: .nan\n").find("supply_pressure_pa"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "  valve:\n    flow_model: laminar\n").find("{iso6358, linear}"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "  valve:\n    typo_key: 1\n").find("pneumatics.valve.typo_key: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf("pneumatics: {}\n").find("sensors: missing required key"), std::string::npos);
}

TEST(RobotProfile, AProfileTheReaderWouldRefuseIsNeverWritten) {
  RobotProfile p;
  p.controller_design.present = true;
  p.controller_design.flow_gain_kg_per_s_v = 0.0;
  try {
    WriteRobotProfile(p, {});
    FAIL() << "an out-of-range profile was written";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller_design.flow_gain_kg_per_s_v"),
              std::string::npos)
        << e.what();
  }
}

TEST(RobotProfile, AnAbsentNegativeDeadZoneFollowsThePositiveOne) {
  const RobotProfile p =
      FromText("sensors: {}\npneumatics:\n  valve:\n    dead_zone_fraction: 0.07\n");
  EXPECT_EQ(p.pneumatics.valve.dead_zone_negative_fraction, 0.07);
  const RobotProfile q = FromText(
      "sensors: {}\npneumatics:\n  valve:\n    dead_zone_fraction: 0.07\n"
      "    dead_zone_negative_fraction: 0.04\n");
  EXPECT_EQ(q.pneumatics.valve.dead_zone_negative_fraction, 0.04);
}

TEST(RobotProfile, CrossKeyChecksNameTheFile) {
  const std::string e = ErrorOf(
      "sensors: {}\npneumatics:\n  friction:\n    coulomb_n: 30\n    static_n: 20\n");
  EXPECT_NE(e.find("profile.yaml: pneumatics.friction.static_n: "), std::string::npos) << e;
}

TEST(RoundTripNumber, IsTheShortestTextThatReadsBack) {
  EXPECT_EQ(RoundTripNumber(6.7e-3), "0.0067");
  EXPECT_EQ(RoundTripNumber(0.45), "0.45");
  EXPECT_EQ(RoundTripNumber(2.3e6), "2300000");
  const double third = 1.0 / 3.0;
  EXPECT_EQ(std::stod(RoundTripNumber(third)), third);
}

std::string PneumaticsErrorOf(const std::string& pneumatics_yaml) {
  try {
    config::YamlSection root =
        config::YamlSection::LoadString(pneumatics_yaml + "\nsensors: {}", "robot_test.yaml");
    ReadRobotProfile(root);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for\n" << pneumatics_yaml;
  return "";
}

void ExpectMentions(const std::string& msg, std::initializer_list<const char*> words) {
  for (const char* w : words) EXPECT_NE(msg.find(w), std::string::npos) << msg << " lacks " << w;
}

TEST(RobotProfileReader, ShippedFileHoldsTheDocumentedDefaults) {
  config::YamlSection root =
      config::YamlSection::LoadFile(std::string(PNEUMARM_SOURCE_DIR) + "/config/robot.yaml");
  const RobotProfile profile = ReadRobotProfile(root);
  const pneumatics::ActuatorParams& p = profile.pneumatics;
  const pneumatics::ActuatorParams d;
  EXPECT_EQ(p.cylinder.area_m2, d.cylinder.area_m2);
  EXPECT_EQ(p.cylinder.dead_volume_a_m3, d.cylinder.dead_volume_a_m3);
  EXPECT_EQ(p.valve.sonic_conductance_m3_per_s_pa, d.valve.sonic_conductance_m3_per_s_pa);
  EXPECT_EQ(p.valve.leak_conductance_exhaust_m3_per_s_pa,
            d.valve.leak_conductance_exhaust_m3_per_s_pa);
  EXPECT_EQ(p.valve.iso.critical_ratio, d.valve.iso.critical_ratio);
  EXPECT_EQ(p.valve.dead_zone_fraction, 0.05);
  EXPECT_EQ(p.valve.dead_zone_negative_fraction, 0.05);  // symmetric unless given
  EXPECT_EQ(p.loop_delay_s, 0.0);
  EXPECT_EQ(p.thermo.initial_pressure_pa, 3.85e5);
  EXPECT_EQ(p.friction.model, pneumatics::FrictionModel::kLuGre);
  EXPECT_EQ(p.friction.viscous_n_s_per_m, 266.55);
  EXPECT_EQ(p.substeps, d.substeps);
  // the rig's further dynamics are off in the design model
  EXPECT_EQ(p.valve.hysteresis_fraction, 0.0);
  EXPECT_EQ(p.friction.pressure_coefficient_n_per_pa, 0.0);
  EXPECT_EQ(p.supply.model, pneumatics::SupplyModel::kIdeal);
  const SensorParams& s = profile.sensors;
  EXPECT_EQ(s.position_resolution_m, SensorParams{}.position_resolution_m);
  EXPECT_EQ(s.pressure_noise_std_pa, SensorParams{}.pressure_noise_std_pa);
}

TEST(RobotProfileReader, ReadsChoicesAndValues) {
  config::YamlSection root = config::YamlSection::LoadString(R"(
pneumatics:
  substeps: 6
  valve: {flow_model: linear, dead_zone_fraction: 0.0, spool_order: 2,
          dead_zone_negative_fraction: 0.07, null_offset_v: -0.03, spool_max_rate_per_s: 30}
  loop_delay: {valve_command_s: 0.0054}
  thermodynamics: {model: energy, polytropic_exponent: 1.2}
  friction: {model: stribeck, static_n: 50}
sensors: {seed: 42, position_noise_std_m: 0}
)",
                                                             "t.yaml");
  const RobotProfile profile = ReadRobotProfile(root);
  const pneumatics::ActuatorParams& p = profile.pneumatics;
  EXPECT_EQ(p.substeps, 6);
  EXPECT_EQ(p.valve.flow_model, pneumatics::ValveFlowModel::kLinear);
  EXPECT_EQ(p.valve.dead_zone_fraction, 0.0);
  EXPECT_EQ(p.valve.spool_order, 2);
  EXPECT_EQ(p.valve.dead_zone_negative_fraction, 0.07);
  EXPECT_EQ(p.valve.null_offset_v, -0.03);
  EXPECT_EQ(p.valve.spool_max_rate_per_s, 30.0);
  EXPECT_EQ(p.loop_delay_s, 0.0054);
  EXPECT_EQ(p.thermo.model, pneumatics::ThermoModel::kEnergy);
  EXPECT_EQ(p.thermo.polytropic_exponent, 1.2);
  EXPECT_EQ(p.friction.model, pneumatics::FrictionModel::kStribeck);
  EXPECT_EQ(p.friction.static_n, 50.0);
  const SensorParams& s = profile.sensors;
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.position_noise_std_m, 0.0);
}

TEST(RobotProfileReader, ReadsTheRigsFurtherDynamics) {
  config::YamlSection root = config::YamlSection::LoadString(R"(
pneumatics:
  valve: {hysteresis_fraction: 0.02}
  friction: {pressure_coefficient_n_per_pa: 2.0e-5}
  supply: {model: line, volume_m3: 1.0e-3, regulator_conductance_m3_per_s_pa: 3.0e-8}
sensors: {}
)",
                                                             "t.yaml");
  const RobotProfile profile = ReadRobotProfile(root);
  const pneumatics::ActuatorParams& p = profile.pneumatics;
  EXPECT_EQ(p.valve.hysteresis_fraction, 0.02);
  EXPECT_EQ(p.friction.pressure_coefficient_n_per_pa, 2.0e-5);
  EXPECT_EQ(p.supply.model, pneumatics::SupplyModel::kLine);
  EXPECT_EQ(p.supply.volume_m3, 1.0e-3);
  EXPECT_EQ(p.supply.regulator_conductance_m3_per_s_pa, 3.0e-8);
}

TEST(RobotProfileReader, EveryBadValueNamesFileAndKey) {
  ExpectMentions(PneumaticsErrorOf("pneumatics: {valve: {hysteresis_fraction: 0.6}}"),
                 {"robot_test.yaml", "pneumatics.valve.hysteresis_fraction"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {friction: {pressure_coefficient_n_per_pa: -1e-5}}"),
                 {"robot_test.yaml", "pneumatics.friction.pressure_coefficient_n_per_pa"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {supply: {model: tank}}"),
                 {"robot_test.yaml", "pneumatics.supply.model", "line"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {supply: {model: line, volume_m3: 1e-6}}"),
                 {"robot_test.yaml", "pneumatics.supply.volume_m3", "1e-4"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {supply: {model: line}, valve: {flow_model: linear}}"),
                 {"robot_test.yaml", "pneumatics.supply.model", "iso6358"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {cylinder: {area_m2: -8e-4}}"),
                 {"robot_test.yaml", "pneumatics.cylinder.area_m2", "[1e-05, 0.1] m^2"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {cylinder: {dead_volume_a_m3: 0}}"),
                 {"robot_test.yaml", "dead_volume_a_m3"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {valve: {supply_pressure_pa: 0.9e5}}"),
                 {"robot_test.yaml", "pneumatics.valve.supply_pressure_pa", "[120000, 2e+06] Pa"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {valve: {dead_zone_fraction: 1.0}}"),
                 {"robot_test.yaml", "pneumatics.valve.dead_zone_fraction"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {loop_delay: {valve_command_s: 0.5}}"),
                 {"robot_test.yaml", "valve_command_s"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {loop_delay: {valve_command: 0.005}}"),
                 {"robot_test.yaml", "valve_command"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {valve: {null_offset_v: 6}}"),
                 {"robot_test.yaml", "null_offset_v"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {friction: {model: coulomb}}"),
                 {"robot_test.yaml", "pneumatics.friction.model", "lugre"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {friction: {static_n: 10}}"),
                 {"robot_test.yaml", "pneumatics.friction.static_n", "coulomb_n"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {valve: {flow_model: turbulent}}"),
                 {"pneumatics.valve.flow_model", "iso6358"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {thermodynamics: {polytropic_exponent: 2.0}}"),
                 {"pneumatics.thermodynamics.polytropic_exponent"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {valve: {spool_order: 3}}"),
                 {"pneumatics.valve.spool_order"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {valve: {supply_presure_pa: 6e5}}"),
                 {"pneumatics.valve.supply_presure_pa", "unknown key"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {cylinder: 3}"), {"pneumatics.cylinder", "mapping"});
  ExpectMentions(PneumaticsErrorOf("pneumatics: {substeps: 0}"), {"pneumatics.substeps"});
}

TEST(RobotProfileReader, BadSensorValuesNameTheKey) {
  config::YamlSection root =
      config::YamlSection::LoadString("pneumatics: {}\nsensors: {pressure_noise_std_pa: -3, bogus: 1}", "s.yaml");
  try {
    ReadRobotProfile(root);
    FAIL() << "negative noise accepted";
  } catch (const InputError& e) {
    ExpectMentions(e.what(), {"s.yaml", "sensors.pressure_noise_std_pa"});
  }
}

}  // namespace
}  // namespace pneumarm::spec

namespace pneumarm::spec {
namespace {

// every numeric key of the profile, tried with the values no rig has: each is refused
// naming its path, or lies within the key's declared range (documented acceptance)
TEST(RobotProfileRanges, EveryNumericKeyRefusesWhatNoRigHasNamingItself) {
  const double kTried[] = {0.0, -1.0, 1e-300, 1e300, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()};
  int refused = 0;
  for (const FlatField& f : Flatten(RobotProfile{})) {
    if (f.kind == FieldKind::kChoice || f.kind == FieldKind::kText || f.kind == FieldKind::kRaw) {
      continue;
    }
    for (const double value : kTried) {
      RobotProfile p;
      const bool inside = value >= f.key.min && value <= f.key.max;
      YAML::Node node(RoundTripNumber(value));
      if (std::isnan(value)) node = YAML::Node(".nan");
      if (std::isinf(value)) node = YAML::Node(".inf");
      try {
        SetField(p, f.path, node, "sweep.yaml");
        EXPECT_TRUE(inside) << f.path << " accepted " << value;
      } catch (const InputError& e) {
        ++refused;
        EXPECT_FALSE(inside && f.kind == FieldKind::kNumber) << f.path << ": " << e.what();
        EXPECT_NE(std::string(e.what()).find("sweep.yaml: " + f.path + ": "), std::string::npos)
            << e.what();
      }
    }
    // the declared range itself is physical: finite, ordered, 1e300 outside it
    EXPECT_LT(f.key.min, f.key.max) << f.path;
    EXPECT_LT(f.key.max, 1e300) << f.path;
    EXPECT_GE(f.key.min, -1e300) << f.path;
    EXPECT_GT(std::string(f.key.range_reason).size(), 5u) << f.path << " has no reason";
  }
  EXPECT_GT(refused, 100);
}

TEST(RobotProfileRanges, SetFieldReachesEveryKeyAndRefusesUnknownPaths) {
  RobotProfile p;
  SetField(p, "pneumatics.valve.dead_zone_fraction", YAML::Node("0.06"), "s.yaml");
  EXPECT_EQ(p.pneumatics.valve.dead_zone_fraction, 0.06);
  SetField(p, "belt.model", YAML::Node("flexible"), "s.yaml");
  EXPECT_EQ(p.belt.model, BeltModel::kFlexible);
  SetField(p, "controller_design.viscous_n_s_per_m", YAML::Node("300"), "s.yaml");
  EXPECT_TRUE(p.controller_design.present);
  EXPECT_EQ(p.controller_design.viscous_n_s_per_m, 300.0);
  try {
    SetField(p, "pneumatics.valve.dead_zone", YAML::Node("0.06"), "s.yaml");
    FAIL() << "an unknown path was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml: pneumatics.valve.dead_zone: not a key"),
              std::string::npos)
        << e.what();
  }
}

TEST(RobotProfileRanges, TheModelKeysAreThePneumaticsAndTheBelt) {
  for (const FlatField& f : Flatten(RobotProfile{})) {
    const bool model = f.path.rfind("pneumatics.", 0) == 0 || f.path.rfind("belt.", 0) == 0;
    EXPECT_EQ(f.changes_model, model) << f.path;
  }
}

}  // namespace
}  // namespace pneumarm::spec
