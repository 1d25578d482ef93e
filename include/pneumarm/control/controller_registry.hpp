#pragma once
// The table of the controllers `pneumarm run` knows: one row per law, declared once.
// The experiment schema's `controller.type` choice list, its documentation and the
// factory the control cycle builds its controller with all read this one table.

#include <memory>
#include <string>
#include <vector>

#include "pneumarm/control/controller.hpp"

namespace pneumarm::control {

struct CycleSpec;

// which controller drives the valve
enum class ControllerKind {
  kSpva,         // fixed gains at the nominal mass
  kPpva,         // gains scheduled on the Steiner equivalent mass of the sampled q3, q4
  kPpvaMujoco,   // gains scheduled on the sample's external mass (the simulation's own)
  kOpenLoop,     // a valve-voltage schedule, no feedback
  kPvaFf,        // PVA with the reference's velocity and acceleration feed-forward
  kSlidingMode,  // sliding mode on the third-order model, with a boundary layer
  kPid,          // PID with anti-windup and the dead-zone inverse
  kCascade,      // force loop inside a position loop, friction compensated
  kPlugin,       // a law from a shared library loaded at run time (plugin_controller.hpp)
};

// the mass the cycle hands a law in ControllerInput::mass_kg
enum class MassSource {
  kSteiner,   // the Steiner law at the sampled q3, q4
  kExternal,  // the sample's external mass (MuJoCo's inertia; NaN on hardware)
};

// one registered law
struct ControllerEntry {
  const char* name;  // the YAML `controller.type`
  ControllerKind kind;
  const char* doc;   // one line for the key table
  MassSource mass;
  // builds the law from the cycle's settings (throws InputError for a bad one);
  // null for the open loop, which the cycle runs itself
  std::unique_ptr<Controller> (*make)(const CycleSpec& spec);
};

// every law, in the order of the schema's choice list
const std::vector<ControllerEntry>& ControllerTable();
// the row of `kind` (every kind has one)
const ControllerEntry& ControllerEntryOf(ControllerKind kind) noexcept;
// "spva", "ppva", "ppva_mujoco", "open_loop", "pva_ff", "sliding_mode", "pid", "cascade",
// "plugin"
const char* ControllerName(ControllerKind kind) noexcept;
// "name (doc) | name (doc) | ...", the schema's documentation of `controller.type`
const std::string& ControllerTypeDoc();
// the law `spec` names, built by its row's factory (null in open loop)
std::unique_ptr<Controller> MakeController(const CycleSpec& spec);

}  // namespace pneumarm::control
