#include "pneumarm/io/sim_plant.hpp"

namespace pneumarm::io {

SimPlant::SimPlant(const experiment::ExperimentSpec& spec, const sim::ArmModel& model)
    : spec_(spec), sim_(model, spec.sensors, spec.seed) {}

double SimPlant::max_command_v() const noexcept { return spec_.pneumatics.valve.max_command_v; }

PlantError SimPlant::OnConfigure() { return PlantError::kOk; }

PlantError SimPlant::OnActivate() {
  sim_.Reset(spec_.joint1.Sample(0.0).position, experiment::ServoTargetsAt(spec_, 0.0));
  period_ = 0;
  return PlantError::kOk;
}

PlantError SimPlant::OnRead(PlantSample& sample) {
  const double t_s = static_cast<double>(period_) * spec_.control_period_s;
  // the simulation diverging (sim::UnstableSimulation) or MuJoCo failing throws: the
  // plant is broken, as a unit with a fault is (Plant::Read reports kDeviceFault)
  sim_.AdvanceTo(t_s);
  // the servos hold their targets of this period until the next read
  sim_.SetServoTargets(experiment::ServoTargetsAt(spec_, t_s));
  const sim::Measurement m = sim_.Measure();
  sample.piston_position_m = m.piston_position_m;
  sample.pressure_a_pa = m.pressure_a_pa;
  sample.pressure_b_pa = m.pressure_b_pa;
  sample.q3_m = m.q3_m;
  sample.q4_rad = m.q4_rad;
  sample.heartbeat = static_cast<std::uint16_t>(period_);
  sample.status = 0;
  sample.me_mujoco_kg = sim_.equivalent_mass_mujoco_kg();
  sample.y_true_m = sim_.piston_position_m();
  const auto q = sim_.joint_positions();
  sample.q2_m = q[1];
  sample.q5_rad = q[4];
  ++period_;
  return PlantError::kOk;
}

PlantError SimPlant::OnWrite(double valve_v) {
  sim_.SetValveCommand(valve_v);
  return PlantError::kOk;
}

PlantError SimPlant::OnDeactivate() {
  sim_.SetValveCommand(0.0);
  return PlantError::kOk;
}

}  // namespace pneumarm::io
