#pragma once
// What one run gave, as pneumarm.Run holds it: the spec, the log's rows (which the
// Python side sees as a numpy array over them) and the metrics.

#include <pybind11/pybind11.h>

#include <memory>
#include <vector>

#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/experiment/metrics.hpp"
#include "pneumarm/io/hw/run_log.hpp"

namespace pneumarm::python {

struct RunResult {
  experiment::ExperimentSpec spec;
  std::vector<io::LogRow> rows;
  experiment::RunMetrics metrics;
};

}  // namespace pneumarm::python
