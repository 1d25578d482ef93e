// The pose of a log row: joints written and forward kinematics consistent with the
// joint axes; the piston carriage and belt clamp moved by R_p q1 along the cylinder in
// the scene (and only they); the overlay text of a row.

#include "pneumarm/render/arm_frame.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "../support/inline_mjcf.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/sim/model.hpp"
#include "render_test_support.hpp"

namespace pneumarm::render {
namespace {

constexpr const char* kScene = PNEUMARM_SOURCE_DIR "/mjcf/scene.xml";

class ArmFrameTest : public ::testing::Test {
 protected:
  ArmFrameTest()
      : model_(sim::Model::LoadXml(kScene)),
        layout_(sim::ReadArmLayout(model_.get(), kScene)),
        data_(model_.get()),
        frame_(model_.get(), layout_, kScene) {}

  const mjModel* m() const { return model_.get(); }
  int Body(const char* name) const { return mj_name2id(m(), mjOBJ_BODY, name); }
  int Geom(const char* name) const { return mj_name2id(m(), mjOBJ_GEOM, name); }

  sim::Model model_;
  sim::ArmLayout layout_;
  sim::Data data_;
  ArmFrame frame_;
};

TEST_F(ArmFrameTest, PoseWritesTheJointsAndMovesTheArmAlongItsAxes) {
  mjData* d = data_.get();
  const double q1 = 0.7;
  frame_.Pose(d, testing::PoseRow(0.0, 0.2, 0.05, 1.0), q1);
  EXPECT_EQ(d->qpos[layout_.qpos_adr[0]], q1);
  EXPECT_EQ(d->qpos[layout_.qpos_adr[2]], 0.05);
  EXPECT_EQ(d->qpos[layout_.qpos_adr[3]], 1.0);
  for (int adr : layout_.finger_qpos_adr) EXPECT_EQ(d->qpos[adr], 0.0);
  const mjtNum arm_before[3] = {d->xpos[3 * Body("arm")], d->xpos[3 * Body("arm") + 1],
                                d->xpos[3 * Body("arm") + 2]};

  // joint 3 slides along the arm's x axis, which joint 1 turns by q1 about z
  frame_.Pose(d, testing::PoseRow(0.0, 0.2, 0.25, 1.0), q1);
  const mjtNum* arm = d->xpos + 3 * Body("arm");
  EXPECT_NEAR(arm[0] - arm_before[0], 0.2 * std::cos(q1), 1e-12);
  EXPECT_NEAR(arm[1] - arm_before[1], 0.2 * std::sin(q1), 1e-12);
  EXPECT_NEAR(arm[2] - arm_before[2], 0.0, 1e-12);
  // the cameras follow the kinematics too (mj_camlight): fixed in the world here
  const int top = mj_name2id(m(), mjOBJ_CAMERA, "top");
  EXPECT_NEAR(d->cam_xpos[3 * top + 2], 2.6, 1e-12);
}

TEST_F(ArmFrameTest, TransmissionGeomsTravelWithThePiston) {
  mjData* d = data_.get();
  const double q1 = -0.6;  // the piston 60 mm towards -x of mid-stroke (R_p = 0.1 m)
  frame_.Pose(d, testing::PoseRow(0.0, 0.165, 0.1, 2.0), q1);

  mjvScene scene;
  mjv_defaultScene(&scene);
  mjv_makeScene(m(), &scene, 1000);
  mjvOption option;
  mjv_defaultOption(&option);
  mjvPerturb perturb;
  mjv_defaultPerturb(&perturb);
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  mjv_updateScene(m(), d, &option, &perturb, &camera, mjCAT_ALL, &scene);
  std::vector<mjvGeom> before(scene.geoms, scene.geoms + scene.ngeom);
  frame_.MoveTransmission(scene, d);

  const double travel_m = layout_.pulley_radius_m * q1;
  int moved = 0;
  for (int g = 0; g < scene.ngeom; ++g) {
    const mjvGeom& now = scene.geoms[g];
    const bool travels = now.objtype == mjOBJ_GEOM &&
                         (now.objid == Geom("piston_carriage") || now.objid == Geom("belt_clamp"));
    const double expected[3] = {travels ? travel_m : 0.0, 0.0, 0.0};
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(now.pos[k] - before[g].pos[k], expected[k], 1e-6) << "scene geom " << g;
    }
    moved += travels;
  }
  EXPECT_EQ(moved, 2);
  mjv_freeScene(&scene);
}

TEST_F(ArmFrameTest, MissingGeomIsAnInputError) {
  const char* xml = R"(<mujoco><worldbody><geom name="floor" type="plane" size="1 1 1"/>
    </worldbody></mujoco>)";
  const pneumarm::testing::MjModelPtr bare = pneumarm::testing::CompileInlineMjcf(xml, "bare.xml");
  ASSERT_NE(bare, nullptr);
  EXPECT_THROW(ArmFrame(bare.get(), layout_, "bare.xml"), InputError);
}

TEST(RowOverlay, ShowsTimeControllerMassErrorAndVoltage) {
  io::LogRow row;
  row.t_s = 12.3456;
  row.me_steiner_kg = 180.49;
  row.e_m = -1.234e-3;
  row.u_v = 0.4567;
  const OverlayText text = RowOverlay(row, "PPVA");
  EXPECT_EQ(text.labels, "time\ncontroller\nm_E\ntracking error\nvalve voltage");
  EXPECT_EQ(text.values, "12.35 s\nPPVA\n180.5 kg\n-1.23 mm\n+0.457 V");
}

}  // namespace
}  // namespace pneumarm::render
