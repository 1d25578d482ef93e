#pragma once
// MuJoCo's process-wide error and warning handlers, and what a simulation does when
// MuJoCo finds its state bad.
//
// By default MuJoCo answers an error (mju_error: out of memory in mjData, a bad
// argument) by printing it, appending it to MUJOCO_LOG.TXT in the working folder and
// ending the process; a warning is printed and appended to the same file. Once
// InstallMujocoHandlers() has run, an error throws MujocoError, which the command line
// reports like any other failure, and a warning goes to stderr only, prefixed
// "pneumarm: MuJoCo warning: ". Nothing is written to the working folder.

#include <mujoco/mujoco.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "pneumarm/input_error.hpp"

namespace pneumarm::sim {

// an error MuJoCo raised through mju_error
class MujocoError : public std::runtime_error {
 public:
  explicit MujocoError(const std::string& message) : std::runtime_error(message) {}
};

// the simulation diverged: MuJoCo found NaN, infinite or huge values (beyond
// mjMAXVAL) in the positions, velocities or accelerations and reset the state. It
// follows from the configuration (timestep, parameters), so it is bad input (exit 2)
class UnstableSimulation : public InputError {
 public:
  explicit UnstableSimulation(const std::string& message) : InputError(message) {}
};

// sets mju_user_error and mju_user_warning where they are not set (an application's or
// a test's own handlers stay); thread-safe; every sim::Model load calls it
void InstallMujocoHandlers();

// `e`, raised by MuJoCo while it computed the step after t_s [s] of the model compiled
// from `file` in `d`, thrown again naming the model file and the time and, for a stack
// overflow, the real reason: the stack (d->nstack numbers, the model's <size nstack>)
// is smaller than a step of the model needs
[[noreturn]] void ThrowInContext(const MujocoError& e, const mjData* d,
                                 const std::filesystem::path& file, double t_s);

// the bad-state warnings MuJoCo has counted in `d` (mjWARN_BADQPOS, BADQVEL, BADQACC)
int BadStateWarnings(const mjData* d);

// throws UnstableSimulation when `d` holds more bad-state warnings than `before`;
// `t_s` is the time of the step that diverged [s]
void ThrowIfDiverged(const mjData* d, int before, double t_s);

}  // namespace pneumarm::sim
