// The comparison of the Steiner-law equivalent mass with MuJoCo's over the workspace,
// checked against an independent evaluation of both at each pose it reports.

#include "pneumarm/sim/inertia_validation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "pneumarm/sim/model.hpp"
#include "pneumarm/sim/steiner_from_model.hpp"

namespace pneumarm::sim {
namespace {

const std::string kScene = std::string(PNEUMARM_SOURCE_DIR) + "/mjcf/scene.xml";

struct Arm {
  Model model = Model::LoadXml(kScene);
  ArmLayout layout = ReadArmLayout(model.get(), kScene);
  inertia::SteinerParams steiner = SteinerParamsFromModel(model.get(), layout, kScene);
};

// MuJoCo's M[0,0] / R_p^2 [kg] at q, from a fresh mjData and the dense matrix
double DenseEquivalentMass_kg(const Arm& arm, const std::array<double, kArmJoints>& q) {
  const mjModel* m = arm.model.get();
  Data data(m);
  for (int i = 0; i < m->nq; ++i) data.get()->qpos[i] = m->qpos0[i];
  for (int j = 0; j < kArmJoints; ++j) data.get()->qpos[arm.layout.qpos_adr[j]] = q[j];
  mj_forward(m, data.get());
  std::vector<mjtNum> dense(static_cast<std::size_t>(m->nv) * m->nv);
  mj_fullM(m, dense.data(), data.get()->qM);
  const double r_m = arm.layout.pulley_radius_m;
  return dense[0] / (r_m * r_m);
}

TEST(InertiaPose, RelativeErrorIsAgainstMujoco) {
  InertiaPose p;
  p.me_steiner_kg = 99.0;
  p.me_mujoco_kg = 100.0;
  EXPECT_DOUBLE_EQ(p.RelativeError(), 0.01);
  p.me_steiner_kg = 101.0;
  EXPECT_DOUBLE_EQ(p.RelativeError(), 0.01);
}

TEST(CompareInertia, KeyframesFirstThenTheGridOverTheJointRanges) {
  const Arm arm;
  InertiaGrid grid;
  grid.q3_points = 3;
  grid.q4_points = 2;
  grid.q2_points = 1;  // the range midpoint, plus the reference 0
  grid.q5_points = 2;  // both range ends, plus the reference 0
  const InertiaComparison cmp = CompareInertia(arm.model.get(), arm.layout, arm.steiner, grid);
  const int keys = arm.model.get()->nkey;
  ASSERT_EQ(keys, 3);
  ASSERT_EQ(cmp.poses.size(), static_cast<std::size_t>(keys + 2 * 3 * 3 * 2));
  EXPECT_EQ(cmp.poses[0].name, "minimum_inertia");
  EXPECT_EQ(cmp.poses[1].name, "intermediate_inertia");
  EXPECT_EQ(cmp.poses[2].name, "maximum_inertia");
  // the paper's three equivalent masses at its three poses (86.5, 134, 180.5 kg)
  EXPECT_NEAR(cmp.poses[0].me_mujoco_kg, 86.5, 0.1);
  EXPECT_NEAR(cmp.poses[1].me_mujoco_kg, 134.0, 0.1);
  EXPECT_NEAR(cmp.poses[2].me_mujoco_kg, 180.5, 0.1);
  // joint 3's grid spans its range -0.01 .. 0.31 m, joint 4's -0.05 .. 3.0 rad
  double q3_lo_m = 1e9, q3_hi_m = -1e9, q4_lo_rad = 1e9, q4_hi_rad = -1e9;
  for (std::size_t i = keys; i < cmp.poses.size(); ++i) {
    const InertiaPose& p = cmp.poses[i];
    EXPECT_EQ(p.name.rfind("grid", 0), 0u) << p.name;
    EXPECT_EQ(p.q[0], 0.0);
    q3_lo_m = std::min(q3_lo_m, p.q[2]);
    q3_hi_m = std::max(q3_hi_m, p.q[2]);
    q4_lo_rad = std::min(q4_lo_rad, p.q[3]);
    q4_hi_rad = std::max(q4_hi_rad, p.q[3]);
    EXPECT_EQ(p.steiner_assumptions_hold, p.q[1] == 0.0 && p.q[4] == 0.0) << p.name;
  }
  EXPECT_DOUBLE_EQ(q3_lo_m, -0.01);
  EXPECT_DOUBLE_EQ(q3_hi_m, 0.31);
  EXPECT_DOUBLE_EQ(q4_lo_rad, -0.05);
  EXPECT_DOUBLE_EQ(q4_hi_rad, 3.0);
}

// `pneumarm inertia --json`'s document: every pose in order, the two maxima, the worst
TEST(InertiaComparisonJson, HoldsEveryPoseAndTheWorst) {
  const Arm arm;
  const InertiaComparison cmp =
      CompareInertia(arm.model.get(), arm.layout, arm.steiner, InertiaGrid{2, 2, 1, 1});
  const nlohmann::ordered_json j = InertiaComparisonJson(cmp);
  ASSERT_EQ(j["poses"].size(), cmp.poses.size());
  for (std::size_t i = 0; i < cmp.poses.size(); ++i) {
    EXPECT_EQ(j["poses"][i]["name"], cmp.poses[i].name);
    EXPECT_EQ(j["poses"][i]["q"].get<std::vector<double>>(),
              std::vector<double>(cmp.poses[i].q.begin(), cmp.poses[i].q.end()));
    EXPECT_EQ(j["poses"][i]["mE_steiner"].get<double>(), cmp.poses[i].me_steiner_kg);
    EXPECT_EQ(j["poses"][i]["mE_mujoco"].get<double>(), cmp.poses[i].me_mujoco_kg);
  }
  EXPECT_EQ(j["max_rel_error"].get<double>(), cmp.max_rel_error);
  EXPECT_EQ(j["max_rel_error_all_joints"].get<double>(), cmp.max_rel_error_all_joints);
  EXPECT_EQ(j["worst"]["name"], cmp.worst.name);
  // the worst pose is the one of the largest relative error over every pose
  EXPECT_DOUBLE_EQ(cmp.worst.RelativeError(), cmp.max_rel_error_all_joints);
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"poses", "max_rel_error", "max_rel_error_all_joints",
                                            "worst"}));
}

TEST(CompareInertia, EachPoseAgreesWithAnIndependentEvaluation) {
  const Arm arm;
  InertiaGrid grid;
  grid.q3_points = 3;
  grid.q4_points = 3;
  grid.q2_points = 2;
  grid.q5_points = 3;
  const InertiaComparison cmp = CompareInertia(arm.model.get(), arm.layout, arm.steiner, grid);
  double max_rel_error = 0.0, max_rel_error_all = 0.0;
  for (const InertiaPose& p : cmp.poses) {
    // MuJoCo's: the dense inertia matrix of a fresh forward pass
    EXPECT_NEAR(p.me_mujoco_kg, DenseEquivalentMass_kg(arm, p.q), 1e-9 * p.me_mujoco_kg) << p.name;
    // Steiner's: eqs. 1-3 at the pose's q3, q4
    EXPECT_DOUBLE_EQ(p.me_steiner_kg,
                     inertia::SteinerEquivalentMass(arm.steiner, p.q[2], p.q[3]).total_kg)
        << p.name;
    const double e = std::fabs(p.me_steiner_kg - p.me_mujoco_kg) / p.me_mujoco_kg;
    if (p.q[1] == 0.0 && p.q[4] == 0.0) max_rel_error = std::max(max_rel_error, e);
    max_rel_error_all = std::max(max_rel_error_all, e);
  }
  EXPECT_EQ(cmp.max_rel_error, max_rel_error);
  EXPECT_EQ(cmp.max_rel_error_all_joints, max_rel_error_all);
  EXPECT_EQ(cmp.worst.RelativeError(), max_rel_error_all);
  // the worst pose has the gripper rolled: q5 is what the Steiner law neglects
  EXPECT_NE(cmp.worst.q[4], 0.0);
  EXPECT_GT(cmp.max_rel_error_all_joints, cmp.max_rel_error);
}

}  // namespace
}  // namespace pneumarm::sim
