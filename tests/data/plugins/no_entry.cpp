// A shared library that is no controller plugin: it exports no
// pneumarm_controller_plugin (the loader must refuse it, naming the entry point).
extern "C" __attribute__((visibility("default"))) double pneumarm_not_a_plugin(double x) {
  return 2.0 * x;
}
