// the program may include every module
#include "pneumarm/emulator/device_model.hpp"
#include "pneumarm/config/yaml_section.hpp"
