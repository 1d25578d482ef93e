#pragma once
// A headless run of an experiment in simulation: the physics stepped at its
// timestep, the ControlCycle sampled every control period with zero-order hold.

#include <functional>
#include <vector>

#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/experiment/run_log.hpp"
#include "pneumarm/sim/simulation.hpp"

namespace pneumarm::experiment {

// called once per control period with its row, after the row is complete
using RowObserver = std::function<void(const LogRow& row, const sim::Simulation& sim)>;

// the targets of the servo-driven joints 2-5 at t_s [s]: the spec's trajectories
sim::ServoTargets ServoTargetsAt(const ExperimentSpec& spec, double t_s) noexcept;

// the compiled model for a spec (model file, pneumatics, physics timestep)
sim::ArmModel BuildArmModel(const ExperimentSpec& spec);

// runs `spec` on `model` (from BuildArmModel; may be shared by concurrent runs) and
// returns one row per control period; a stop signal received while a
// config::InterruptionScope lives ends it with config::Interrupted
std::vector<LogRow> RunExperiment(const ExperimentSpec& spec, const sim::ArmModel& model,
                                  const RowObserver& observer = {});

}  // namespace pneumarm::experiment
