// A controller plugin built for another ABI version than this pneumarm's (the loader
// must refuse it before it reads anything of the table but the version).
#include "pneumarm/control/plugin_abi.h"

extern "C" __attribute__((visibility("default"))) const pneumarm_plugin_table*
pneumarm_controller_plugin(void) {
  // only the version is filled: a loader that read further would meet null pointers
  static const pneumarm_plugin_table table = {PNEUMARM_PLUGIN_ABI_VERSION + 1, nullptr, nullptr,
                                              nullptr, 0, nullptr, nullptr, nullptr, nullptr};
  return &table;
}
