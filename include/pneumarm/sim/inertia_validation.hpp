#pragma once
// Steiner-law equivalent mass (eqs. 1-3) against the one MuJoCo computes from the
// model (M[0,0] / R_p^2), over a grid of the workspace.

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

#include "pneumarm/inertia/steiner_model.hpp"
#include "pneumarm/sim/arm_layout.hpp"

namespace pneumarm::sim {

// one configuration and the two equivalent masses there
struct InertiaPose {
  std::string name;
  std::array<double, kArmJoints> q{};  // joint1..joint5 [rad or m], model order
  double me_steiner_kg = 0.0;
  double me_mujoco_kg = 0.0;
  bool steiner_assumptions_hold = true;  // q2 and q5 at their reference (zero)
  double RelativeError() const;          // |steiner - mujoco| / mujoco
};

// grid resolution: points per joint range (q3, q4) and for the joints Steiner neglects (q2, q5)
struct InertiaGrid {
  int q3_points = 13;
  int q4_points = 13;
  int q2_points = 3;
  int q5_points = 5;
};

struct InertiaComparison {
  std::vector<InertiaPose> poses;  // the model's keyframes first, then the grid
  double max_rel_error = 0.0;            // over poses where q2 = q5 = 0
  double max_rel_error_all_joints = 0.0;  // over every pose
  InertiaPose worst;                      // the pose of max_rel_error_all_joints
};

// evaluates both models at the model's keyframes and over the grid of joint ranges
InertiaComparison CompareInertia(const mjModel* m, const ArmLayout& layout,
                                 const inertia::SteinerParams& steiner, const InertiaGrid& grid);

// the comparison as `pneumarm inertia --json` prints it: {poses: [{name, q, mE_steiner,
// mE_mujoco}], max_rel_error, max_rel_error_all_joints, worst} (masses in kg, q in model
// order)
nlohmann::ordered_json InertiaComparisonJson(const InertiaComparison& c);

}  // namespace pneumarm::sim
