#include "pneumarm/sim/model.hpp"
// an include of a folder that is no module (any more)
#include "pneumarm/io/emulator/device_model.hpp"
