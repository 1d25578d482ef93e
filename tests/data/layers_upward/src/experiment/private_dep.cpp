// a source may include its private dependency and what its dependencies export
#include "pneumarm/plot/gnuplot.hpp"
#include "pneumarm/io/hw/plant.hpp"
#include "pneumarm/config/yaml_section.hpp"
