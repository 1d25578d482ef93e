#pragma once
// A GoogleTest fixture that fails the test on any MuJoCo warning raised while it runs
// (mju_user_warning installed for the test, the previous handler restored after).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

namespace pneumarm::testing {

class NoMujocoWarnings : public ::testing::Test {
 protected:
  static void OnWarning(const char* msg) { ADD_FAILURE() << "MuJoCo warning: " << msg; }
  void SetUp() override {
    previous_ = mju_user_warning;
    mju_user_warning = &OnWarning;
  }
  void TearDown() override { mju_user_warning = previous_; }
  void (*previous_)(const char*) = nullptr;
};

}  // namespace pneumarm::testing
