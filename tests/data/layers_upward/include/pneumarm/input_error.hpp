#pragma once
// the headers at the root include only each other
#include "pneumarm/other_root.hpp"
#include "pneumarm/config/yaml_section.hpp"
