#include "pneumarm/experiment/runner.hpp"

#include <optional>

#include "pneumarm/input_error.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/sim/mujoco_messages.hpp"

namespace pneumarm::experiment {

sim::ServoTargets ServoTargetsAt(const ExperimentSpec& spec, double t_s) noexcept {
  return {spec.joint2.Sample(t_s).position, spec.joint3.Sample(t_s).position,
          spec.joint4.Sample(t_s).position, spec.joint5.Sample(t_s).position};
}

sim::ArmModel BuildArmModel(const ExperimentSpec& spec) {
  return sim::ArmModel(spec.model_file, spec.pneumatics, spec.physics_timestep_s, spec.belt);
}

sim::SimPlantConfig SimPlantConfigOf(const ExperimentSpec& spec) {
  sim::SimPlantConfig c;
  c.sensors = spec.sensors;
  c.seed = spec.seed;
  c.control_period_s = spec.control_period_s;
  c.initial_position_m = spec.joint1.Sample(0.0).position;
  c.servo_targets = [&spec](double t_s) { return ServoTargetsAt(spec, t_s); };
  return c;
}

namespace {

// the loop's settings for a run of `spec` in simulation: unpaced, no real-time
// scheduling, no signal handling, no soft limits (the end stops are the physics')
io::RtLoopOptions SimulationLoopOptions(const ExperimentSpec& spec) {
  io::RtLoopOptions o;
  o.period_s = spec.control_period_s;
  o.duration_s = spec.duration_s;
  o.realtime = false;
  o.paced = false;
  o.stop_on_signal = false;
  return o;
}

// rethrows the plant's failure, if it holds one; a divergence names the files whose
// parameters made it (the same robot may run stably in another experiment)
void RethrowNamingFiles(const sim::SimPlant& plant, const ExperimentSpec& spec) {
  try {
    plant.RethrowFailure();
  } catch (const sim::UnstableSimulation& e) {
    std::string files = spec.file.string();
    if (!spec.robot_file.empty()) files += " (robot " + spec.robot_file.string() + ")";
    throw sim::UnstableSimulation(files + ": " + e.what());
  }
}

}  // namespace

std::vector<io::LogRow> RunExperiment(const ExperimentSpec& spec, const sim::ArmModel& model,
                                      const std::function<void(const io::LogRow&)>& on_row,
                                      control::ExternalController* external) {
  sim::SimPlant plant(model, SimPlantConfigOf(spec));
  std::optional<control::ControlCycle> cycle;
  if (external) {
    cycle.emplace(CycleSpecOf(spec), model.steiner(), *external);
  } else {
    cycle.emplace(CycleSpecOf(spec), model.steiner());
  }
  io::RtLoopOptions options = SimulationLoopOptions(spec);
  options.truth = [&plant] { return plant.truth(); };
  options.on_row = on_row;
  if (plant.Configure() != io::PlantError::kOk) RethrowNamingFiles(plant, spec);
  io::RtLoopResult result = io::RunRtLoop(plant, *cycle, options);
  if (result.reason == io::SafeStopReason::kSignal) {
    throw config::Interrupted(config::ReceivedStopSignal());
  }
  if (result.reason != io::SafeStopReason::kCompleted) {
    RethrowNamingFiles(plant, spec);
    throw InputError(spec.file.string() + ": the run stopped at t = " +
                     std::to_string(result.stop_t_s) + " s: " + io::SafeStopName(result.reason) +
                     (result.detail.empty() ? "" : ": " + result.detail));
  }
  return std::move(result.rows);
}

}  // namespace pneumarm::experiment
