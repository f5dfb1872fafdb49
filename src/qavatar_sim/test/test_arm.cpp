// The arm layer (configure/activate/read/write, hold) and the gripper controller.
#include <gtest/gtest.h>

#include <algorithm>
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
                         std::hypot(s.eef_orientation[2], s.eef_orientation[3])),
              1.0, 1e-9);
  // Wrong size: error with an "expected X, found Y" message, and the arm holds.
  qs::ArmCommand bad;
  bad.joint_velocity = {0.1, 0.2};
  EXPECT_EQ(arm.write(bad), qs::ReturnType::kError);
  EXPECT_NE(arm.last_error().find("expected 7 joint velocities, found 2"), std::string::npos)
      << arm.last_error();
  for (double v : arm.velocity_controller().target()) EXPECT_EQ(v, 0.0);
  // A valid command is clipped to the controller's +-0.5 rad/s.
  qs::ArmCommand ok;
  ok.joint_velocity = {0.2, -3.0, 0, 0, 0, 0, 0.7};
  ok.gripper = 1.0;
  ASSERT_EQ(arm.write(ok), qs::ReturnType::kOk);
  EXPECT_EQ(arm.velocity_controller().target()[1], -0.5);
  EXPECT_EQ(arm.velocity_controller().target()[6], 0.5);
  EXPECT_EQ(arm.gripper_controller()->command(), 1.0);
  // Hold: zero velocity, the gripper command's sign 0 (the fingers stay where they are).
  arm.hold();
  for (double v : arm.velocity_controller().target()) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(arm.gripper_controller()->command(), 0.0);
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

// robosuite integrates the SIGN of the gripper action: 0.01 per physics step, 0.25 per control
// step, from 0 (half open) at a reset, clipped to [-1, 1].
TEST(GripperController, IntegratesTheSignOfTheCommand) {
  qs::GripperController g;
  g.reset();
  EXPECT_EQ(g.position(), 0.0);
  EXPECT_DOUBLE_EQ(g.servo_setpoint(0.04, 0.0), 0.02);
  g.set_command(0.3);  // any positive value closes at the same rate
  for (int i = 0; i < 25; ++i) g.tick();
  EXPECT_NEAR(g.position(), 0.25, 1e-12);
  g.set_command(1.0);
  for (int i = 0; i < 200; ++i) g.tick();
  EXPECT_DOUBLE_EQ(g.position(), 1.0);  // clipped
  EXPECT_DOUBLE_EQ(g.servo_setpoint(0.04, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(g.servo_setpoint(-0.04, 0.0), 0.0);
  g.set_command(0.0);  // sign 0 holds
  for (int i = 0; i < 25; ++i) g.tick();
  EXPECT_DOUBLE_EQ(g.position(), 1.0);
  g.set_command(-7.0);  // clipped to -1; moves by 0.01 per tick
  EXPECT_DOUBLE_EQ(g.command(), -1.0);
  for (int i = 0; i < 50; ++i) g.tick();
  EXPECT_NEAR(g.position(), 0.5, 1e-12);
}

// Through the env: k control steps of a constant action move the command by 0.25 k (clipped),
// from 0 at the reset, whatever the magnitude of the action.
TEST(GripperController, CommandAfterKControlStepsOfAConstantAction) {
  for (const std::string robot : {"panda", "ur5e"}) {
    auto env = qs::make_env("door", robot, {}, QAVATAR_SIM_SOURCE_MODELS);
    const size_t dim = env->spec().action_space.dim();
    for (double g : {0.4, -1.0}) {
      env->reset(0);
      std::vector<double> a(dim, 0.0);
      a.back() = g;
      for (int k = 1; k <= 6; ++k) {
        env->step(a);
        const double expected = std::clamp(0.25 * k * (g > 0 ? 1.0 : -1.0), -1.0, 1.0);
        EXPECT_NEAR(env->arm().gripper_controller()->position(), expected, 1e-9)
            << robot << " g " << g << " k " << k;
      }
    }
  }
}

// Finger signs are robosuite's: Panda finger 1 opens toward +0.04, finger 2 toward -0.04; the
// reset state is robosuite's init_qpos (+-0.020833), near where c = 0 holds them (+-0.02).
TEST(GripperController, PandaFingerSignsAndHalfOpenReset) {
  auto env = qs::make_env("door", "panda", {}, QAVATAR_SIM_SOURCE_MODELS);
  env->reset(0);
  const auto& adr = env->arm().gripper_qpos_address();
  EXPECT_NEAR(env->data()->qpos[adr[0]], 0.020833, 1e-12);
  EXPECT_NEAR(env->data()->qpos[adr[1]], -0.020833, 1e-12);
  std::vector<double> open(env->spec().action_space.dim(), 0.0);
  open.back() = -1.0;
  for (int t = 0; t < 20; ++t) env->step(open);
  EXPECT_NEAR(env->data()->qpos[adr[0]], 0.04, 0.003);
  EXPECT_NEAR(env->data()->qpos[adr[1]], -0.04, 0.003);
}
