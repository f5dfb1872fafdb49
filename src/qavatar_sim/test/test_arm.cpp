// The arm layer (configure/activate/read/write, hold) and the gripper controller.
#include <gtest/gtest.h>

#include <cmath>

#include "qavatar_sim/registry.hpp"

namespace qs = qavatar_sim;

TEST(Arm, LifecycleReadWriteAndHold) {
  auto env = qs::make_env("door", "panda", {}, QAVATAR_SIM_SOURCE_MODELS);
  env->reset(0);
  qs::MujocoArm& arm = env->arm();
  EXPECT_TRUE(arm.active());
  qs::ArmState s;
  ASSERT_EQ(arm.read(&s), qs::ReturnType::kOk);
  EXPECT_EQ(s.position.size(), 7u);
  EXPECT_EQ(s.gripper_position.size(), 2u);
  EXPECT_NEAR(std::hypot(std::hypot(s.eef_orientation[0], s.eef_orientation[1]),
                         std::hypot(s.eef_orientation[2], s.eef_orientation[3])), 1.0, 1e-9);
  // Wrong size: error with an "expected X, found Y" message, and the arm holds.
  qs::ArmCommand bad;
  bad.joint_velocity = {0.1, 0.2};
  EXPECT_EQ(arm.write(bad), qs::ReturnType::kError);
  EXPECT_NE(arm.last_error().find("expected 7 joint velocities, found 2"), std::string::npos) << arm.last_error();
  for (double v : arm.velocity_controller().target()) EXPECT_EQ(v, 0.0);
  // A valid command is clipped to the controller's +-0.5 rad/s.
  qs::ArmCommand ok;
  ok.joint_velocity = {0.2, -3.0, 0, 0, 0, 0, 0.7};
  ok.gripper = 1.0;
  ASSERT_EQ(arm.write(ok), qs::ReturnType::kOk);
  EXPECT_EQ(arm.velocity_controller().target()[1], -0.5);
  EXPECT_EQ(arm.velocity_controller().target()[6], 0.5);
  EXPECT_NEAR(arm.gripper_controller()->setpoint(), -1.0 + qs::MujocoArm::kGripperStep, 1e-12);
  // Hold: zero velocity, gripper keeps moving toward the last accepted command.
  arm.hold();
  for (double v : arm.velocity_controller().target()) EXPECT_EQ(v, 0.0);
  EXPECT_NEAR(arm.gripper_controller()->setpoint(), -1.0 + 2 * qs::MujocoArm::kGripperStep, 1e-12);
  ASSERT_EQ(arm.on_deactivate(), qs::ReturnType::kOk);
  EXPECT_EQ(arm.write(ok), qs::ReturnType::kError);
}

TEST(Arm, HoldKeepsTheArmStillUnderGravity) {
  for (const std::string robot : {"panda", "ur5e"}) {
    auto env = qs::make_env("wipe", robot, {}, QAVATAR_SIM_SOURCE_MODELS);
    env->reset(2);
    const auto& adr = env->arm().qpos_address();
    std::vector<double> q0;
    for (int a : adr) q0.push_back(env->data()->qpos[a]);
    for (int t = 0; t < 40; ++t) env->hold();  // 2 s
    for (size_t i = 0; i < adr.size(); ++i) {
      EXPECT_NEAR(env->data()->qpos[adr[i]], q0[i], 0.01) << robot << " joint " << i;
    }
  }
}

TEST(GripperController, MovesAtABoundedRate) {
  qs::GripperController g(0.04, 0.0, 0.2);
  g.reset(-1.0);
  EXPECT_DOUBLE_EQ(g.servo_setpoint(), 0.04);
  g.set_command(1.0);
  for (int i = 0; i < 5; ++i) g.tick();
  EXPECT_NEAR(g.setpoint(), 0.0, 1e-12);
  EXPECT_NEAR(g.servo_setpoint(), 0.02, 1e-12);
  for (int i = 0; i < 10; ++i) g.tick();
  EXPECT_DOUBLE_EQ(g.setpoint(), 1.0);
  EXPECT_DOUBLE_EQ(g.servo_setpoint(), 0.0);
  g.set_command(7.0);  // clipped
  EXPECT_DOUBLE_EQ(g.command(), 1.0);
}
