#include "pneumarm/experiment/control_cycle.hpp"

#include <algorithm>
#include <cmath>

namespace pneumarm::experiment {

ControlCycle::ControlCycle(const ExperimentSpec& spec, const inertia::SteinerParams& steiner)
    : spec_(spec), steiner_(steiner) {
  if (spec.controller != ControllerKind::kOpenLoop) {
    pva_ = std::make_unique<control::PvaController>(spec.pva);
  }
}

void ControlCycle::Reset() noexcept {
  if (pva_) pva_->Reset();
}

double ControlCycle::Step(const sim::Measurement& m, double me_mujoco_kg, LogRow& row) noexcept {
  const double t = m.t_s;
  const control::TrajectoryPoint ref = spec_.joint1.Sample(t);
  const double me_steiner_kg = inertia::SteinerEquivalentMass(steiner_, m.q3_m, m.q4_rad).total_kg;

  double u_v = 0.0;
  if (pva_) {
    control::ControllerInput in;
    in.t_s = t;
    in.y_m = m.piston_position_m;
    in.y_d_m = ref.position;
    in.dy_d_m_per_s = ref.velocity;
    in.ddy_d_m_per_s2 = ref.acceleration;
    in.mass_kg = spec_.controller == ControllerKind::kPpvaMujoco ? me_mujoco_kg : me_steiner_kg;
    u_v = pva_->Step(in);
    const control::PvaGains& g = pva_->telemetry().gains;
    row.kp_v_per_m = g.kp;
    row.kv_v_s_per_m = g.kv;
    row.ka_v_s2_per_m = g.ka;
  } else {
    u_v = ValveScheduleAt(spec_.valve_schedule, t) +
          spec_.position_hold_gain_v_per_m * (ref.position - m.piston_position_m);
    const double limit_v = spec_.pneumatics.valve.max_command_v;
    u_v = std::clamp(u_v, -limit_v, limit_v);
  }

  row.t_s = t;
  row.y_d_m = ref.position;
  row.y_m = m.piston_position_m;
  row.e_m = ref.position - m.piston_position_m;
  row.u_v = u_v;
  row.p1_pa = m.pressure_a_pa;
  row.p2_pa = m.pressure_b_pa;
  row.me_steiner_kg = me_steiner_kg;
  row.me_mujoco_kg = me_mujoco_kg;
  row.q3_m = m.q3_m;
  row.q3_d_m = spec_.joint3.Sample(t).position;
  row.q4_rad = m.q4_rad;
  row.q4_d_rad = spec_.joint4.Sample(t).position;
  return u_v;
}

}  // namespace pneumarm::experiment
