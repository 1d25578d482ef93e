#pragma once
// The arm as URDF, built through urdfdom's model from the compiled MJCF: one link per
// body (with its inertial), one joint per MuJoCo joint, fixed joints for welded
// bodies, under a root link "world".

#include <mujoco/mujoco.h>

#include <filesystem>
#include <string>

namespace pneumarm::sim {

// the URDF text of the model's kinematic tree and inertias
std::string ExportUrdf(const mjModel* m, const std::string& robot_name);

// writes ExportUrdf() to `file` atomically; throws InputError if it cannot
void WriteUrdf(const mjModel* m, const std::string& robot_name, const std::filesystem::path& file);

}  // namespace pneumarm::sim
