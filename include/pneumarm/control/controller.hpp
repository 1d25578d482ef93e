#pragma once
// The controller interface of the first joint, shared by simulation and hardware:
// the caller samples the plant every period and calls Step(), which must be
// real-time safe (no allocation, exceptions or I/O).

namespace pneumarm::control {

// what the controller sees at one sample
struct ControllerInput {
  double t_s = 0.0;              // time [s]
  double y_m = 0.0;              // measured piston position [m]
  double y_d_m = 0.0;            // desired position [m]
  double dy_d_m_per_s = 0.0;     // desired velocity [m/s]
  double ddy_d_m_per_s2 = 0.0;   // desired acceleration [m/s^2]
  // equivalent mass for gain scheduling [kg], computed by the caller (Steiner
  // model or MuJoCo's joint-space inertia); ignored by fixed-gain controllers
  double mass_kg = 0.0;
};

// the state-feedback gains a controller used in its last step (zeros for one without)
struct FeedbackGains {
  double kp_v_per_m = 0.0;
  double kv_v_s_per_m = 0.0;
  double ka_v_s2_per_m = 0.0;
};

// a sampled controller returning the valve command
class Controller {
 public:
  virtual ~Controller() = default;

  // forgets all history (differentiator state, last gains): as at construction
  virtual void Reset() noexcept = 0;
  // one control period: the valve command [V]
  virtual double Step(const ControllerInput& input) noexcept = 0;
  // the period the controller expects Step() to be called at [s]
  virtual double period_s() const noexcept = 0;
  // the gains of the last Step(), for the telemetry
  virtual FeedbackGains last_gains() const noexcept { return {}; }
};

}  // namespace pneumarm::control
