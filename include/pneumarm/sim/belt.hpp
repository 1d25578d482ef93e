#pragma once
// The timing belt between the cylinder's clamp and joint 1's pulley as a flexible mode:
// the cylinder side (piston, clamp, belt and auxiliary pulleys, reflected into joint 1's
// armature as in the rigid model) and the arm side (joint 1's body tree) coupled by a
// spring and a damper. The MJCF describes the rigid arm; a flexible belt compiles it with
// a second hinge `belt` inserted right after joint1 in the same body, about the same
// axis: joint1 is then the cylinder side's angle (the actuator drives it, the piston
// sensor reads it) and joint1 + belt the arm side's, and the belt joint's stiffness and
// damping are the belt's, reflected to the pulley: k_theta = k R_p^2, c_theta = c R_p^2.
// M[0,0] stays the whole reflected inertia (armature + arm), M[1,1] is the arm side's.

#include <mujoco/mujoco.h>

#include <filesystem>

#include "pneumarm/spec/robot_profile.hpp"
#include "pneumarm/sim/model.hpp"

namespace pneumarm::sim {

// the name of the hinge a flexible belt adds
inline constexpr const char* kBeltJoint = "belt";

// the belt's parameters: the robot profile's `belt:` (spec/robot_profile.hpp declares them)
using spec::BeltModel;
using spec::BeltParams;

// compiles `mjcf` (a rigid-arm MJCF that ReadArmLayout accepts) with the belt: rigid is
// Model::LoadXml; flexible inserts the belt joint after joint1 (and a 0 for it into every
// keyframe's qpos and qvel) in the file that declares joint1, compiles that edit from
// memory, and writes the stiffness and damping into the belt joint. Throws InputError
// naming the file if the model cannot take the belt (no joint1, a joint already named
// `belt`, a keyframe without joint1's value)
Model LoadArmModel(const std::filesystem::path& mjcf, const BeltParams& belt);

// the belt joint's id, or -1 in a rigid model
int BeltJointId(const mjModel* m);

}  // namespace pneumarm::sim
