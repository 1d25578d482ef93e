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

#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/sim/model.hpp"

namespace pneumarm::sim {

// the name of the hinge a flexible belt adds
inline constexpr const char* kBeltJoint = "belt";

enum class BeltModel {
  kRigid,     // the design model: joint 1 carries the arm directly (no belt joint)
  kFlexible,  // the belt joint between the cylinder side and the arm side
};

struct BeltParams {
  BeltModel model = BeltModel::kRigid;
  // linear stiffness at the piston of the belt's two branches in parallel [N/m].
  // Assumption: a 25 mm polyurethane HTD 5M belt with steel cords (the class of
  // mjcf/README.md's belt mass), specific spring rate c_spec = 632.5 kN (ELATECH
  // catalogue), over two branches of 0.55 m free span (from the clamp at mid-stroke along
  // the straight run to an auxiliary pulley, 0.25 m, then to the primary pulley, 0.30 m:
  // the spans of mjcf/cylindrical_arm.xml): 2 c_spec / 0.55 m
  double stiffness_n_per_m = 2.3e6;
  // linear damping at the piston [N s/m]. Assumption: a damping ratio of about 0.05 of
  // the mode at the 134 kg pose (2 * 0.05 * sqrt(k * 2.41 kg)); polyurethane belts' loss
  // factors are about 0.1
  double damping_n_s_per_m = 235.0;
};

// reads a robot profile's `belt:` mapping (model, stiffness_n_per_m, damping_n_s_per_m)
// and finishes it; every key is optional
BeltParams ReadBelt(config::YamlSection& belt);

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
