#include "pneumarm/control/control_cycle.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace pneumarm::control {

ControlCycle::ControlCycle(CycleSpec spec, const inertia::SteinerParams& steiner)
    : spec_(std::move(spec)),
      steiner_(steiner),
      entry_(&ControllerEntryOf(spec_.controller)),
      controller_(MakeController(spec_)) {}

void ControlCycle::Reset() noexcept {
  if (controller_) controller_->Reset();
}

double ControlCycle::Step(const Sample& sample, Telemetry& out) noexcept {
  const double t = sample.t_s;
  const TrajectoryPoint ref = spec_.joint1.Sample(t);
  const double me_steiner_kg =
      inertia::SteinerEquivalentMass(steiner_, sample.q3_m, sample.q4_rad).total_kg;

  double u_v = 0.0;
  out.kp_v_per_m = out.kv_v_s_per_m = out.ka_v_s2_per_m = 0.0;
  if (controller_) {
    ControllerInput in;
    in.t_s = t;
    in.y_m = sample.piston_position_m;
    in.y_d_m = ref.position;
    in.dy_d_m_per_s = ref.velocity;
    in.ddy_d_m_per_s2 = ref.acceleration;
    in.mass_kg =
        entry_->mass == MassSource::kExternal ? sample.external_mass_kg : me_steiner_kg;
    in.p_a_pa = sample.pressure_a_pa;
    in.p_b_pa = sample.pressure_b_pa;
    u_v = controller_->Step(in);
    const FeedbackGains g = controller_->last_gains();
    out.kp_v_per_m = g.kp_v_per_m;
    out.kv_v_s_per_m = g.kv_v_s_per_m;
    out.ka_v_s2_per_m = g.ka_v_s2_per_m;
  } else {
    u_v = ValveScheduleAt(spec_.valve_schedule, t) +
          spec_.position_hold_gain_v_per_m * (ref.position - sample.piston_position_m);
    u_v = std::clamp(u_v, -spec_.max_command_v, spec_.max_command_v);
  }

  out.t_s = t;
  out.y_d_m = ref.position;
  out.y_m = sample.piston_position_m;
  out.e_m = ref.position - sample.piston_position_m;
  out.u_v = u_v;
  out.p1_pa = sample.pressure_a_pa;
  out.p2_pa = sample.pressure_b_pa;
  out.me_steiner_kg = me_steiner_kg;
  out.me_external_kg = sample.external_mass_kg;
  out.q3_m = sample.q3_m;
  out.q3_d_m = spec_.joint3.Sample(t).position;
  out.q4_rad = sample.q4_rad;
  out.q4_d_rad = spec_.joint4.Sample(t).position;
  return u_v;
}

}  // namespace pneumarm::control
