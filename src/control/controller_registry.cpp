#include "pneumarm/control/controller_registry.hpp"

#include "pneumarm/control/cascade_controller.hpp"
#include "pneumarm/control/control_cycle.hpp"
#include "pneumarm/control/pid_controller.hpp"
#include "pneumarm/control/plugin_controller.hpp"
#include "pneumarm/control/pva_controller.hpp"
#include "pneumarm/control/sliding_mode_controller.hpp"

namespace pneumarm::control {
namespace {

// the PVA laws differ in how their gains follow the mass and in the feed-forward: the
// row's kind decides, whatever the spec's PvaConfig says (pva_ff keeps its `mode`)
std::unique_ptr<Controller> MakeSpva(const CycleSpec& spec) {
  PvaConfig config = spec.pva;
  config.mode = PvaMode::kFixed;
  config.reference_feedforward = false;
  return std::make_unique<PvaController>(config);
}
std::unique_ptr<Controller> MakePpva(const CycleSpec& spec) {
  PvaConfig config = spec.pva;
  config.mode = PvaMode::kScheduled;
  config.reference_feedforward = false;
  return std::make_unique<PvaController>(config);
}
std::unique_ptr<Controller> MakePvaFf(const CycleSpec& spec) {
  PvaConfig config = spec.pva;
  config.reference_feedforward = true;
  return std::make_unique<PvaController>(config);
}
std::unique_ptr<Controller> MakeSlidingMode(const CycleSpec& spec) {
  return std::make_unique<SlidingModeController>(spec.pva, spec.sliding_mode);
}
std::unique_ptr<Controller> MakePid(const CycleSpec& spec) {
  return std::make_unique<PidController>(spec.pva, spec.pid);
}
std::unique_ptr<Controller> MakeCascade(const CycleSpec& spec) {
  return std::make_unique<CascadeController>(spec.pva, spec.cascade);
}
std::unique_ptr<Controller> MakePlugin(const CycleSpec& spec) {
  return std::make_unique<PluginController>(spec.pva, spec.plugin, spec.max_command_v);
}

}  // namespace

const std::vector<ControllerEntry>& ControllerTable() {
  static const std::vector<ControllerEntry> table = {
      {"spva", ControllerKind::kSpva, "fixed-gain PVA, eq. 6", MassSource::kSteiner, &MakeSpva},
      {"ppva", ControllerKind::kPpva, "PVA with gains on the Steiner mass", MassSource::kSteiner,
       &MakePpva},
      {"ppva_mujoco", ControllerKind::kPpvaMujoco, "PVA with gains on MuJoCo's inertia",
       MassSource::kExternal, &MakePpva},
      {"open_loop", ControllerKind::kOpenLoop, "a valve schedule", MassSource::kSteiner, nullptr},
      {"pva_ff", ControllerKind::kPvaFf, "PVA with the reference's velocity and acceleration "
       "feed-forward", MassSource::kSteiner, &MakePvaFf},
      {"sliding_mode", ControllerKind::kSlidingMode, "sliding mode with a boundary layer",
       MassSource::kSteiner, &MakeSlidingMode},
      {"pid", ControllerKind::kPid, "PID with anti-windup and the dead-zone inverse",
       MassSource::kSteiner, &MakePid},
      {"cascade", ControllerKind::kCascade, "force loop inside a position loop, friction "
       "compensated", MassSource::kSteiner, &MakeCascade},
      {"plugin", ControllerKind::kPlugin, "a law from a shared library, `library` and "
       "`params`", MassSource::kSteiner, &MakePlugin},
  };
  return table;
}

const ControllerEntry& ControllerEntryOf(ControllerKind kind) noexcept {
  const std::vector<ControllerEntry>& table = ControllerTable();
  for (const ControllerEntry& entry : table) {
    if (entry.kind == kind) return entry;
  }
  return table.front();  // unreachable: every kind has a row (a test enumerates them)
}

const char* ControllerName(ControllerKind kind) noexcept { return ControllerEntryOf(kind).name; }

const std::string& ControllerTypeDoc() {
  static const std::string doc = [] {
    std::string text;
    for (const ControllerEntry& entry : ControllerTable()) {
      if (!text.empty()) text += " | ";
      text += std::string(entry.name) + " (" + entry.doc + ")";
    }
    return text;
  }();
  return doc;
}

std::unique_ptr<Controller> MakeController(const CycleSpec& spec) {
  const ControllerEntry& entry = ControllerEntryOf(spec.controller);
  return entry.make ? entry.make(spec) : nullptr;
}

}  // namespace pneumarm::control
