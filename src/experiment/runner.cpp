#include "pneumarm/experiment/runner.hpp"

#include <cmath>

#include "pneumarm/config/interruption.hpp"
#include "pneumarm/experiment/control_cycle.hpp"

namespace pneumarm::experiment {
sim::ServoTargets ServoTargetsAt(const ExperimentSpec& spec, double t_s) noexcept {
  return {spec.joint2.Sample(t_s).position, spec.joint3.Sample(t_s).position,
          spec.joint4.Sample(t_s).position, spec.joint5.Sample(t_s).position};
}

sim::ArmModel BuildArmModel(const ExperimentSpec& spec) {
  return sim::ArmModel(spec.model_file, spec.pneumatics, spec.physics_timestep_s);
}

std::vector<LogRow> RunExperiment(const ExperimentSpec& spec, const sim::ArmModel& model,
                                  const RowObserver& observer) {
  sim::Simulation sim(model, spec.sensors, spec.seed);
  sim.Reset(spec.joint1.Sample(0.0).position, ServoTargetsAt(spec, 0.0));
  ControlCycle cycle(spec, model.steiner());

  const long periods = std::lround(spec.duration_s / spec.control_period_s);
  std::vector<LogRow> rows;
  rows.reserve(static_cast<std::size_t>(periods) + 1);
  for (long k = 0; k <= periods; ++k) {
    config::ThrowIfInterrupted();  // a stop signal ends the run here, once per period
    // sample at the start of period k, then hold the command for the period
    const double t_s = k * spec.control_period_s;
    sim.AdvanceTo(t_s);
    sim::Measurement m = sim.Measure();
    m.t_s = t_s;  // the nominal sample time, not MuJoCo's accumulated sum of steps
    LogRow row;
    const double u_v = cycle.Step(m, sim.equivalent_mass_mujoco_kg(), row);
    const std::array<double, sim::kArmJoints> q = sim.joint_positions();
    row.y_true_m = sim.piston_position_m();
    row.q2_m = q[1];
    row.q5_rad = q[4];
    sim.SetValveCommand(u_v);
    sim.SetServoTargets(ServoTargetsAt(spec, t_s));
    if (observer) observer(row, sim);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace pneumarm::experiment
