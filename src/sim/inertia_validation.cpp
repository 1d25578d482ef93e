#include "pneumarm/sim/inertia_validation.hpp"

#include <cmath>
#include <cstdio>

#include "pneumarm/sim/model.hpp"

namespace pneumarm::sim {
namespace {

// `points` values spanning [lo, hi] (their midpoint when points == 1)
std::vector<double> Span(double lo, double hi, int points) {
  if (points <= 1) return {0.5 * (lo + hi)};
  std::vector<double> v(points);
  for (int i = 0; i < points; ++i) v[i] = lo + (hi - lo) * i / (points - 1);
  return v;
}

}  // namespace

double InertiaPose::RelativeError() const {
  return std::abs(me_steiner_kg - me_mujoco_kg) / me_mujoco_kg;
}

InertiaComparison CompareInertia(const mjModel* m, const ArmLayout& layout,
                                 const inertia::SteinerParams& steiner, const InertiaGrid& grid) {
  Data scratch(m);
  mjData* d = scratch.get();
  InertiaComparison out;

  const auto evaluate = [&](std::string name, const std::array<double, kArmJoints>& q) {
    ComputeInertiaAt(m, d, layout, q);
    InertiaPose pose;
    pose.name = std::move(name);
    pose.q = q;
    pose.me_mujoco_kg = MujocoEquivalentMass(m, d, layout);
    pose.me_steiner_kg = inertia::SteinerEquivalentMass(steiner, q[2], q[3]).total_kg;
    pose.steiner_assumptions_hold = q[1] == 0.0 && q[4] == 0.0;
    out.poses.push_back(pose);
  };

  for (int k = 0; k < m->nkey; ++k) {
    std::array<double, kArmJoints> q{};
    for (int j = 0; j < kArmJoints; ++j) q[j] = m->key_qpos[k * m->nq + layout.qpos_adr[j]];
    evaluate(std::string(m->names + m->name_keyadr[k]), q);
  }

  const auto range = [&](int j) {
    const int id = layout.joint_id[j];
    return std::array<double, 2>{m->jnt_range[2 * id], m->jnt_range[2 * id + 1]};
  };
  const auto r2 = range(1), r3 = range(2), r4 = range(3), r5 = range(4);
  std::vector<double> q2s = Span(r2[0], r2[1], grid.q2_points);
  std::vector<double> q5s = Span(r5[0], r5[1], grid.q5_points);
  q2s.insert(q2s.begin(), 0.0);
  q5s.insert(q5s.begin(), 0.0);
  char name[96];
  for (double q2 : q2s) {
    for (double q5 : q5s) {
      for (double q3 : Span(r3[0], r3[1], grid.q3_points)) {
        for (double q4 : Span(r4[0], r4[1], grid.q4_points)) {
          std::snprintf(name, sizeof name, "grid q2=%.3f q3=%.3f q4=%.3f q5=%.3f", q2, q3, q4, q5);
          evaluate(name, {0.0, q2, q3, q4, q5});
        }
      }
    }
  }

  for (const InertiaPose& p : out.poses) {
    const double e = p.RelativeError();
    if (p.steiner_assumptions_hold && e > out.max_rel_error) out.max_rel_error = e;
    if (e >= out.max_rel_error_all_joints) {
      out.max_rel_error_all_joints = e;
      out.worst = p;
    }
  }
  return out;
}

namespace {

nlohmann::ordered_json PoseJson(const InertiaPose& p) {
  return {
      {"name", p.name}, {"q", p.q}, {"mE_steiner", p.me_steiner_kg}, {"mE_mujoco", p.me_mujoco_kg}};
}

}  // namespace

nlohmann::ordered_json InertiaComparisonJson(const InertiaComparison& c) {
  nlohmann::ordered_json out;
  out["poses"] = nlohmann::ordered_json::array();
  for (const InertiaPose& p : c.poses) out["poses"].push_back(PoseJson(p));
  out["max_rel_error"] = c.max_rel_error;
  out["max_rel_error_all_joints"] = c.max_rel_error_all_joints;
  out["worst"] = PoseJson(c.worst);
  return out;
}

}  // namespace pneumarm::sim
