#pragma once
// Writing a controller plugin in C++ (docs/controllers.md, "Writing a controller
// plugin"): the law is a class
//
//   class MyLaw {
//    public:
//     // takes all memory, reads setup.params[i] (the value of kParams[i]); a setting
//     // it refuses: throw a std::exception whose what() says why (pneumarm reports
//     // it against the experiment file, exit code 2)
//     explicit MyLaw(const pneumarm_plugin_setup& setup);
//     void Reset() noexcept;  // as after construction
//     // one control period: the command [V] before the dead-zone inverse
//     double Step(const pneumarm_plugin_input& in, pneumarm_plugin_gains& gains) noexcept;
//   };
//
// and one line in one source file of the shared library:
//
//   static const pneumarm_plugin_param kParams[] = {{"gain", "V/m", 0.0, 100.0, 10.0, "..."}};
//   PNEUMARM_CONTROLLER_PLUGIN(MyLaw, "my_law", "one line on it", kParams)
//
// (PNEUMARM_CONTROLLER_PLUGIN_WITHOUT_PARAMS(MyLaw, "my_law", "...") for a law without
// parameters). This header needs nothing of pneumarm's libraries: a plugin links no
// pneumarm code, it only includes this header and control/plugin_abi.h.

#include <cstddef>
#include <cstdio>
#include <exception>

#include "pneumarm/control/plugin_abi.h"

namespace pneumarm::plugin {

// the table's functions for the class `Law`
template <class Law>
struct Thunks {
  static void* Create(const pneumarm_plugin_setup* setup, char* error, std::size_t size) {
    try {
      return new Law(*setup);
    } catch (const std::exception& e) {
      std::snprintf(error, size, "%s", e.what());
    } catch (...) {
      std::snprintf(error, size, "%s", "construction failed (an exception that is not a "
                                       "std::exception)");
    }
    return nullptr;
  }
  static void Reset(void* law) noexcept { static_cast<Law*>(law)->Reset(); }
  static double Step(void* law, const pneumarm_plugin_input* in,
                     pneumarm_plugin_gains* gains) noexcept {
    return static_cast<Law*>(law)->Step(*in, *gains);
  }
  static void Destroy(void* law) noexcept { delete static_cast<Law*>(law); }

  // the table of a law with `count` parameters declared at `params`
  static pneumarm_plugin_table Table(const char* name, const char* doc,
                                     const pneumarm_plugin_param* params, std::size_t count) {
    return {PNEUMARM_PLUGIN_ABI_VERSION, name, doc, params, count, &Create, &Reset, &Step,
            &Destroy};
  }
};

// the number of entries of a parameter array
template <std::size_t N>
constexpr std::size_t ParamCount(const pneumarm_plugin_param (&)[N]) noexcept {
  return N;
}

}  // namespace pneumarm::plugin

#if defined(__GNUC__)
#define PNEUMARM_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define PNEUMARM_PLUGIN_EXPORT
#endif

// the library's entry point for the class `Law`, its parameters the array `params`
#define PNEUMARM_CONTROLLER_PLUGIN(Law, name, doc, params)                                  \
  extern "C" PNEUMARM_PLUGIN_EXPORT const pneumarm_plugin_table* pneumarm_controller_plugin( \
      void) {                                                                               \
    static const pneumarm_plugin_table table = ::pneumarm::plugin::Thunks<Law>::Table(     \
        name, doc, params, ::pneumarm::plugin::ParamCount(params));                         \
    return &table;                                                                          \
  }

// the same for a law without parameters
#define PNEUMARM_CONTROLLER_PLUGIN_WITHOUT_PARAMS(Law, name, doc)                           \
  extern "C" PNEUMARM_PLUGIN_EXPORT const pneumarm_plugin_table* pneumarm_controller_plugin( \
      void) {                                                                               \
    static const pneumarm_plugin_table table =                                              \
        ::pneumarm::plugin::Thunks<Law>::Table(name, doc, nullptr, 0);                      \
    return &table;                                                                          \
  }
