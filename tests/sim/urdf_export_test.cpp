// The URDF export against the MJCF it came from, and against urdfdom's own checker.

#include "pneumarm/sim/urdf_export.hpp"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "pneumarm/sim/model.hpp"

namespace pneumarm::sim {
namespace {

const std::string kArm = std::string(PNEUMARM_SOURCE_DIR) + "/mjcf/cylindrical_arm.xml";

// urdfdom writes numbers with 6 significant digits: compare to 1e-5 relative
double Tol(double v) { return 1e-5 * std::abs(v) + 1e-12; }

TEST(UrdfExport, MassesInertiasAndAxesMatchTheMjcf) {
  const Model model = Model::LoadXml(kArm);
  const mjModel* m = model.get();
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(ExportUrdf(m, "cylindrical_arm"));
  ASSERT_TRUE(urdf);
  double total_mjcf = 0.0, total_urdf = 0.0;
  for (int b = 1; b < m->nbody; ++b) {
    const std::string name = m->names + m->name_bodyadr[b];
    const urdf::LinkConstSharedPtr link = urdf->getLink(name);
    ASSERT_TRUE(link) << name;
    ASSERT_TRUE(link->inertial) << name;
    EXPECT_NEAR(link->inertial->mass, m->body_mass[b], Tol(m->body_mass[b])) << name;
    for (int i = 0; i < 3; ++i) {
      const double urdf_moment[3] = {link->inertial->ixx, link->inertial->iyy, link->inertial->izz};
      EXPECT_NEAR(urdf_moment[i], m->body_inertia[3 * b + i], Tol(m->body_inertia[3 * b + i]))
          << name;
    }
    for (int i = 0; i < 3; ++i) {
      const double urdf_pos[3] = {link->inertial->origin.position.x,
                                  link->inertial->origin.position.y,
                                  link->inertial->origin.position.z};
      EXPECT_NEAR(urdf_pos[i], m->body_ipos[3 * b + i], Tol(m->body_ipos[3 * b + i])) << name;
    }
    total_mjcf += m->body_mass[b];
    total_urdf += link->inertial->mass;
  }
  EXPECT_NEAR(total_urdf, total_mjcf, Tol(total_mjcf));
  for (int j = 0; j < m->njnt; ++j) {
    const std::string name = m->names + m->name_jntadr[j];
    const urdf::JointConstSharedPtr joint = urdf->getJoint(name);
    ASSERT_TRUE(joint) << name;
    EXPECT_NEAR(joint->axis.x, m->jnt_axis[3 * j], 1e-12) << name;
    EXPECT_NEAR(joint->axis.y, m->jnt_axis[3 * j + 1], 1e-12) << name;
    EXPECT_NEAR(joint->axis.z, m->jnt_axis[3 * j + 2], 1e-12) << name;
    EXPECT_EQ(joint->type,
              m->jnt_type[j] == mjJNT_SLIDE ? urdf::Joint::PRISMATIC : urdf::Joint::REVOLUTE)
        << name;
    EXPECT_DOUBLE_EQ(joint->limits->lower, m->jnt_range[2 * j]) << name;
    EXPECT_DOUBLE_EQ(joint->limits->upper, m->jnt_range[2 * j + 1]) << name;
  }
}

}  // namespace
}  // namespace pneumarm::sim
