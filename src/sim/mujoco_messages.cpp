#include "pneumarm/sim/mujoco_messages.hpp"

#include <cstdio>
#include <mutex>

namespace pneumarm::sim {
namespace {

// MuJoCo calls these from inside its C functions; the error handler must not return.
// MuJoCo is built with unwind tables, so a C++ exception crosses its frames (MuJoCo's
// own Python bindings do the same)
[[noreturn]] void ThrowMujocoError(const char* message) {
  throw MujocoError(std::string("MuJoCo: ") + message);
}

void PrintMujocoWarning(const char* message) {
  std::fprintf(stderr, "pneumarm: MuJoCo warning: %s\n", message);
}

constexpr mjtWarning kBadState[] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC};

const char* BadStateName(mjtWarning w) {
  switch (w) {
    case mjWARN_BADQPOS:
      return "positions";
    case mjWARN_BADQVEL:
      return "velocities";
    default:
      return "accelerations";
  }
}

}  // namespace

void InstallMujocoHandlers() {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  if (mju_user_error == nullptr) mju_user_error = ThrowMujocoError;
  if (mju_user_warning == nullptr) mju_user_warning = PrintMujocoWarning;
}

int BadStateWarnings(const mjData* d) {
  int count = 0;
  for (mjtWarning w : kBadState) count += d->warning[w].number;
  return count;
}

void ThrowInContext(const MujocoError& e, const mjData* d, const std::filesystem::path& file,
                    double t_s) {
  char when[64];
  std::snprintf(when, sizeof(when), "the step after t = %.6f s", t_s);
  std::string message = std::string(e.what()) + " (model " + file.string() + ", " + when + ")";
  if (message.find("tack overflow") != std::string::npos) {
    // the scratch stack holds d->nstack numbers (mjtNum): the model's <size nstack>, or,
    // when the attribute is absent, what MuJoCo's compiler sized for the model
    message += ": MuJoCo's scratch stack of " + std::to_string(d->nstack) +
               " numbers (the model's <size nstack>) is smaller than one step of this "
               "model needs; remove nstack from <size> (MuJoCo then sizes the stack for "
               "the model) or raise it";
  }
  throw MujocoError(message);
}

void ThrowIfDiverged(const mjData* d, int before, double t_s) {
  if (BadStateWarnings(d) <= before) return;
  for (mjtWarning w : kBadState) {
    if (d->warning[w].number == 0) continue;
    char text[320];
    std::snprintf(text, sizeof(text),
                  "the simulation diverged in the step after t = %.6f s: MuJoCo found NaN, "
                  "infinite or huge %s (degree of freedom %d) and reset the state; a smaller "
                  "physics_timestep_s or other parameters in the robot and experiment files "
                  "are needed",
                  t_s, BadStateName(w), d->warning[w].lastinfo);
    throw UnstableSimulation(text);
  }
}

}  // namespace pneumarm::sim
