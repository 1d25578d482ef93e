#pragma once
// One control period, the same code in simulation and on hardware: measurement ->
// scheduling mass (Steiner at the measured q3, q4, or MuJoCo's) -> controller ->
// valve command, and the log row of that period. Real-time safe after construction.

#include <memory>

#include "pneumarm/control/pva_controller.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/experiment/run_log.hpp"
#include "pneumarm/inertia/steiner_model.hpp"
#include "pneumarm/sim/simulation.hpp"

namespace pneumarm::experiment {

class ControlCycle {
 public:
  // `spec` and `steiner` must outlive the cycle
  ControlCycle(const ExperimentSpec& spec, const inertia::SteinerParams& steiner);

  void Reset() noexcept;

  // the valve command [V] for this period from measurement `m`; `me_mujoco_kg` is
  // MuJoCo's equivalent mass (simulation) or NaN (hardware, where only Steiner exists);
  // fills every field of `row` that the controller knows
  double Step(const sim::Measurement& m, double me_mujoco_kg, LogRow& row) noexcept;

 private:
  const ExperimentSpec& spec_;
  const inertia::SteinerParams& steiner_;
  std::unique_ptr<control::PvaController> pva_;  // null in open loop
};

}  // namespace pneumarm::experiment
