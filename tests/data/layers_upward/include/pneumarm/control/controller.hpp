#pragma once
#include "pneumarm/input_error.hpp"
