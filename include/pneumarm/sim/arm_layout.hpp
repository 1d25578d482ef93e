#pragma once
// Where the arm's joints, servos and custom fields sit in a compiled model, found
// once at load by name (mjcf/cylindrical_arm.xml) and checked.

#include <mujoco/mujoco.h>

#include <array>
#include <string>

#include "pneumarm/inertia/steiner_model.hpp"

namespace pneumarm::sim {

// number of robot joints (joint1 .. joint5); the gripper's fingers come on top
inline constexpr int kArmJoints = 5;

struct ArmLayout {
  std::array<int, kArmJoints> joint_id{};    // joint1 .. joint5
  std::array<int, kArmJoints> qpos_adr{};    // their qpos addresses
  std::array<int, kArmJoints> dof_adr{};     // their dof addresses
  std::array<int, kArmJoints> servo_id{-1, -1, -1, -1, -1};  // position servos of joints 2-5 (joint1: -1)
  std::array<int, 2> finger_qpos_adr{};
  std::array<int, 2> finger_servo_id{};
  double pulley_radius_m = 0.0;              // R_p: piston travel per joint-1 radian
  inertia::TransmissionParams transmission;  // the parts reflected into joint 1
};

// finds and checks the layout: joint1 a hinge about z first in the tree, joint 1's
// armature equal to the transmission's reflected inertia (eq. 3); throws InputError
// naming `origin` (the model file) otherwise
ArmLayout ReadArmLayout(const mjModel* m, const std::string& origin);

// MuJoCo's equivalent mass at the piston, M[0,0] / R_p^2 [kg], from d->qM (valid after
// mj_crb or any step)
double MujocoEquivalentMass(const mjModel* m, const mjData* d, const ArmLayout& layout);

// sets joints 1-5 to q (rad or m) with the fingers closed, and computes qM in d
void ComputeInertiaAt(const mjModel* m, mjData* d, const ArmLayout& layout,
                      const std::array<double, kArmJoints>& q);

}  // namespace pneumarm::sim
