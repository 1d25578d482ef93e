#pragma once
// A headless run of an experiment in simulation: the one control loop (io/hw/rt_loop)
// over the simulated plant, unpaced; the physics stepped at its timestep, the control
// cycle sampled every control period with zero-order hold.

#include <functional>
#include <vector>

#include "pneumarm/control/control_cycle.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/io/hw/rt_loop.hpp"
#include "pneumarm/io/hw/run_log.hpp"
#include "pneumarm/sim/sim_plant.hpp"
#include "pneumarm/sim/simulation.hpp"

namespace pneumarm::experiment {

// the targets of the servo-driven joints 2-5 at t_s [s]: the spec's trajectories
sim::ServoTargets ServoTargetsAt(const ExperimentSpec& spec, double t_s) noexcept;

// the compiled model for a spec (model file, pneumatics, physics timestep)
sim::ArmModel BuildArmModel(const ExperimentSpec& spec);

// the simulated plant's settings for a spec (`spec` must outlive the plant)
sim::SimPlantConfig SimPlantConfigOf(const ExperimentSpec& spec);

// runs `spec` on `model` (from BuildArmModel; may be shared by concurrent runs) and
// returns one row per control period, each also told to `on_row` when complete;
// rethrows what stopped the simulation (UnstableSimulation, MujocoError); a stop
// signal received while a config::InterruptionScope lives ends it with
// config::Interrupted. With `external`, that law commands the valve in place of the
// spec's controller (control/external_controller.hpp); a non-finite command from it
// ends the run with an InputError saying so
std::vector<io::LogRow> RunExperiment(const ExperimentSpec& spec, const sim::ArmModel& model,
                                      const std::function<void(const io::LogRow&)>& on_row = {},
                                      control::ExternalController* external = nullptr);

}  // namespace pneumarm::experiment
