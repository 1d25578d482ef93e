#include "pneumarm/render/arm_frame.hpp"

#include <cmath>
#include <cstdio>

#include "pneumarm/sim/model.hpp"

namespace pneumarm::render {

ArmFrame::ArmFrame(const mjModel* m, const sim::ArmLayout& layout, const std::string& origin)
    : model_(m),
      layout_(layout),
      barrel_geom_(sim::RequireId(m, mjOBJ_GEOM, "cylinder_barrel", origin)),
      travelling_{sim::RequireId(m, mjOBJ_GEOM, "piston_carriage", origin),
                  sim::RequireId(m, mjOBJ_GEOM, "belt_clamp", origin)} {}

void ArmFrame::Pose(mjData* d, const io::LogRow& row, double q1_rad) const {
  // a log from hardware has no q2, q5 (NaN): they are drawn at their zero
  const auto known = [](double q) { return std::isfinite(q) ? q : 0.0; };
  const double q[sim::kArmJoints] = {q1_rad, known(row.q2_m), row.q3_m, row.q4_rad,
                                     known(row.q5_rad)};
  for (int j = 0; j < sim::kArmJoints; ++j) d->qpos[layout_.qpos_adr[j]] = q[j];
  for (int adr : layout_.finger_qpos_adr) d->qpos[adr] = 0.0;
  for (int i = 0; i < model_->nv; ++i) d->qvel[i] = 0.0;
  // bodies and geoms, then the cameras and lights (which mj_kinematics leaves alone)
  mj_kinematics(model_, d);
  mj_comPos(model_, d);
  mj_camlight(model_, d);
}

void ArmFrame::MoveTransmission(mjvScene& scene, const mjData* d) const {
  const double travel_m = layout_.pulley_radius_m * d->qpos[layout_.qpos_adr[0]];
  // the barrel's local z axis, in world coordinates: column 2 of its rotation matrix
  const mjtNum* rot = d->geom_xmat + 9 * barrel_geom_;
  const double axis[3] = {rot[2], rot[5], rot[8]};
  for (int g = 0; g < scene.ngeom; ++g) {
    mjvGeom& geom = scene.geoms[g];
    if (geom.objtype != mjOBJ_GEOM) continue;
    if (geom.objid != travelling_[0] && geom.objid != travelling_[1]) continue;
    for (int k = 0; k < 3; ++k) geom.pos[k] += static_cast<float>(travel_m * axis[k]);
  }
}

OverlayText RowOverlay(const io::LogRow& row, const std::string& controller_name) {
  char values[256];
  std::snprintf(values, sizeof values, "%.2f s\n%s\n%.1f kg\n%+.2f mm\n%+.3f V", row.t_s,
                controller_name.c_str(), row.me_steiner_kg, 1e3 * row.e_m, row.u_v);
  return {"time\ncontroller\nm_E\ntracking error\nvalve voltage", values};
}

}  // namespace pneumarm::render
