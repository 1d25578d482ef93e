#pragma once
// a header naming its module's private dependency: refused (its consumers lack it)
#include "pneumarm/sim/model.hpp"
#include "pneumarm/control/controller.hpp"
#include "pneumarm/plot/gnuplot.hpp"
