#pragma once
// the hardware side reaching the emulator above it: refused
#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/emulator/device_model.hpp"
