// An example controller plugin: the PVA of eq. 6 with the reference's feed-forward
// (the built-in `pva_ff` law with scheduled gains, control/pva_controller.hpp), written
// against the plugin ABI alone. Each period it designs eq. 12's gains on the model the
// host hands it at the scheduling mass,
//   kp = a0d / b0,  kv = (a1d - a1) / b0,  ka = (a2d - a2) / b0,
// and returns
//   u = g (kp e + kv (dy_d - v) + ka (ddy_d - a)) + f (a1 dy_d + a2 ddy_d) / b0,
// with the host's velocity v and acceleration a of the measured position. At its
// defaults (g = f = 1) every operation is the built-in law's, in its order, so the two
// give the same commands to the last bit (tests/data/plugin_consumer checks the logs).
//
// Real-time: Step() allocates nothing, does no I/O and runs in a fixed number of
// operations; all it keeps is the desired poles and the two scales.

#include <stdexcept>

#include "pneumarm/control/controller_plugin.hpp"

namespace {

class PvaFfLaw {
 public:
  explicit PvaFfLaw(const pneumarm_plugin_setup& setup)
      : poles_(setup.poles), gain_scale_(setup.params[0]), feedforward_scale_(setup.params[1]) {
    if (!(setup.nominal_model.b0 > 0.0)) {
      throw std::invalid_argument("the design model's input gain b0 must be > 0");
    }
  }

  void Reset() noexcept {}

  double Step(const pneumarm_plugin_input& in, pneumarm_plugin_gains& gains) noexcept {
    const pneumarm_plugin_model& m = in.model;
    gains.kp_v_per_m = gain_scale_ * (poles_.a0d / m.b0);
    gains.kv_v_s_per_m = gain_scale_ * ((poles_.a1d - m.a1) / m.b0);
    gains.ka_v_s2_per_m = gain_scale_ * ((poles_.a2d - m.a2) / m.b0);
    const double u_ff_v =
        feedforward_scale_ * ((m.a1 * in.dy_d_m_per_s + m.a2 * in.ddy_d_m_per_s2) / m.b0);
    return gains.kp_v_per_m * (in.y_d_m - in.y_m) +
           gains.kv_v_s_per_m * (in.dy_d_m_per_s - in.dy_m_per_s) +
           gains.ka_v_s2_per_m * (in.ddy_d_m_per_s2 - in.ddy_m_per_s2) + u_ff_v;
  }

 private:
  pneumarm_plugin_poles poles_;
  double gain_scale_;
  double feedforward_scale_;
};

const pneumarm_plugin_param kParams[] = {
    {"gain_scale", "-", 0.25, 4.0, 1.0,
     "the three feedback gains times this (1: eq. 12's, the poles as designed; a quarter "
     "to four times keeps the loop's bandwidth within the 1.8 ms loop's reach)"},
    {"feedforward_scale", "-", 0.0, 1.5, 1.0,
     "the reference feed-forward times this (0: the paper's PVA, 1: pva_ff)"},
};

}  // namespace

PNEUMARM_CONTROLLER_PLUGIN(PvaFfLaw, "pva_ff_example",
                           "PVA with the reference's feed-forward, gains on the model's mass",
                           kParams)
