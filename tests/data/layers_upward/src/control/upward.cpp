// control reaches up into sim: refused
#include "pneumarm/control/controller.hpp"
#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/input_error.hpp"

#include "pneumarm/sim/model.hpp"
