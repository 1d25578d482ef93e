#pragma once
// Readers of config/robot.yaml's `pneumatics:` and `sensors:` sections into the
// pneumatic actuator's and the sensors' parameter structs. Every key is optional and
// defaults to the struct's value; every bad value is an InputError naming the file
// and the key. The caller composes the top level (other sections) and finishes it.

#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/pneumatics/pneumatic_actuator.hpp"
#include "pneumarm/sim/sensors.hpp"

namespace pneumarm::sim {

// reads the `pneumatics:` mapping (cylinder, valve, thermodynamics, friction,
// substeps), finishes it and validates the result
pneumatics::ActuatorParams ReadPneumatics(config::YamlSection& pneumatics);

// reads the `sensors:` mapping and finishes it
SensorParams ReadSensors(config::YamlSection& sensors);

}  // namespace pneumarm::sim
