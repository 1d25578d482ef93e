#pragma once
// The MuJoCo simulation in process as a Plant: each read advances the physics by one
// control period (under the command written in the previous one, zero-order hold),
// so a loop over a SimPlant is the in-process run of the experiment, in step with the
// wall clock only as far as the loop paces it.

#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/io/plant.hpp"
#include "pneumarm/sim/simulation.hpp"

namespace pneumarm::io {

class SimPlant final : public Plant {
 public:
  // `spec` and `model` (experiment::BuildArmModel(spec)) must outlive the plant
  SimPlant(const experiment::ExperimentSpec& spec, const sim::ArmModel& model);

  double max_command_v() const noexcept override;
  bool lockstep() const noexcept override { return true; }
  // the simulation (time, true state)
  const sim::Simulation& simulation() const noexcept { return sim_; }

 protected:
  PlantError OnConfigure() override;
  // resets the simulation to the experiment's initial state, time 0 (MuJoCo's errors
  // propagate as exceptions, which Plant turns into kDeviceFault)
  PlantError OnActivate() override;
  PlantError OnRead(PlantSample& sample) override;
  PlantError OnWrite(double valve_v) override;
  PlantError OnDeactivate() override;

 private:
  const experiment::ExperimentSpec& spec_;
  sim::Simulation sim_;
  long period_ = 0;  // reads since activation
};

}  // namespace pneumarm::io
