// A well-formed controller plugin whose law refuses every setting it is given: the
// refusal must reach the experiment's reader as an input error, before any run.
#include <stdexcept>

#include "pneumarm/control/controller_plugin.hpp"

namespace {

class Refusing {
 public:
  explicit Refusing(const pneumarm_plugin_setup& setup) {
    throw std::invalid_argument("period_s " + std::to_string(setup.period_s) +
                                " s is not the 1 s this law is designed for");
  }
  void Reset() noexcept {}
  double Step(const pneumarm_plugin_input&, pneumarm_plugin_gains&) noexcept { return 0.0; }
};

}  // namespace

PNEUMARM_CONTROLLER_PLUGIN_WITHOUT_PARAMS(Refusing, "refusing", "refuses every setting")
