// A controller plugin whose table declares one parameter twice: the loader must refuse
// the table, naming the parameter, before any law is created.
#include "pneumarm/control/controller_plugin.hpp"

namespace {

class Law {
 public:
  explicit Law(const pneumarm_plugin_setup&) {}
  void Reset() noexcept {}
  double Step(const pneumarm_plugin_input&, pneumarm_plugin_gains&) noexcept { return 0.0; }
};

const pneumarm_plugin_param kParams[] = {
    {"gain", "V/m", 0.0, 10.0, 1.0, "a gain"},
    {"gain", "V/m", 0.0, 10.0, 1.0, "the same name again"},
};

}  // namespace

PNEUMARM_CONTROLLER_PLUGIN(Law, "twice_declared", "declares gain twice", kParams)
