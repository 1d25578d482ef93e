#pragma once
// The arm as one frame shows it: the joints of a log row written into an mjData
// (forward kinematics only, no dynamics), the transmission geoms of the base moved
// with the piston, and the overlay text of the row.

#include <mujoco/mujoco.h>

#include <string>

#include "pneumarm/io/hw/run_log.hpp"
#include "pneumarm/render/offscreen_renderer.hpp"
#include "pneumarm/sim/arm_layout.hpp"

namespace pneumarm::render {

// the arm's pose and transmission for one log row, on one model
class ArmFrame {
 public:
  // finds the cylinder (cylinder_barrel) and the geoms that travel with the piston
  // (piston_carriage, belt_clamp); throws InputError naming `origin` if one is missing.
  // `m` must outlive the frame.
  ArmFrame(const mjModel* m, const sim::ArmLayout& layout, const std::string& origin);

  // sets joint 1 to q1_rad [rad], joints 2-5 to the row's q2 [m], q3 [m], q4 [rad],
  // q5 [rad] (q2, q5 at 0 where the log has none: NaN from hardware), closes the fingers,
  // zeroes the velocities and computes the positions of
  // bodies, geoms, cameras and lights (mj_kinematics, mj_comPos, mj_camlight)
  void Pose(mjData* d, const io::LogRow& row, double q1_rad) const;

  // moves the piston carriage and the belt clamp (static geoms of the base) in `scene`
  // along the cylinder's axis by the piston's travel from mid-stroke, R_p q1 [m]
  void MoveTransmission(mjvScene& scene, const mjData* d) const;

 private:
  const mjModel* model_;
  sim::ArmLayout layout_;
  int barrel_geom_;     // cylinder_barrel: its z axis is the stroke's direction
  int travelling_[2];   // piston_carriage, belt_clamp
};

// the overlay of one row: time, controller, equivalent mass, tracking error, valve voltage
OverlayText RowOverlay(const io::LogRow& row, const std::string& controller_name);

}  // namespace pneumarm::render
