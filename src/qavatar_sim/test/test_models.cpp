// Models: robosuite's inertials, joint parameters and gripper actuation (task version 3; the
// kinematics are checked by test_robosuite_facts' rest-pose grip sites), and the errors for
// missing or invalid MJCF.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_sim/registry.hpp"
#include "qavatar_sim/scene.hpp"
#include "qavatar_sim/tasks/door.hpp"

namespace qs = qavatar_sim;
namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector3d;

TEST(Models, RobosuiteInertialsAndJointParameters) {
  auto ur = qs::make_env("door", "ur5e", {}, QAVATAR_SIM_SOURCE_MODELS);
  auto mass = [](qs::SimEnv& e, const char* body) {
    return e.model()->body_mass[mj_name2id(e.model(), mjOBJ_BODY, body)];
  };
  auto dof = [](qs::SimEnv& e, const char* joint) {
    return e.model()->jnt_dofadr[mj_name2id(e.model(), mjOBJ_JOINT, joint)];
  };
  EXPECT_DOUBLE_EQ(mass(*ur, "ur5e_base"), 0.0);
  EXPECT_DOUBLE_EQ(mass(*ur, "ur5e_upper_arm"), 8.393);
  EXPECT_DOUBLE_EQ(mass(*ur, "ur5e_wrist_3"), 0.1889);
  const int ua = mj_name2id(ur->model(), mjOBJ_BODY, "ur5e_upper_arm");
  EXPECT_DOUBLE_EQ(ur->model()->body_inertia[3 * ua], 0.133886);
  EXPECT_DOUBLE_EQ(ur->model()->body_ipos[3 * ua + 2], 0.2125);
  // UR5e: the XML's damping 0.001 and frictionloss 0.01 are kept; armature 5/(i+1).
  EXPECT_DOUBLE_EQ(ur->model()->dof_damping[dof(*ur, "ur5e_elbow")], 0.001);
  EXPECT_DOUBLE_EQ(ur->model()->dof_frictionloss[dof(*ur, "ur5e_elbow")], 0.01);
  EXPECT_NEAR(ur->model()->dof_armature[dof(*ur, "ur5e_wrist_3")], 5.0 / 6.0, 1e-6);
  // The Robotiq: 0.158 kg in all.
  double robotiq = 0.0;
  for (int b = 0; b < ur->model()->nbody; ++b)
    if (std::string(mj_id2name(ur->model(), mjOBJ_BODY, b)).rfind("robotiq", 0) == 0)
      robotiq += ur->model()->body_mass[b];
  EXPECT_NEAR(robotiq, 0.158, 5e-4);
  auto pa = qs::make_env("door", "panda", {}, QAVATAR_SIM_SOURCE_MODELS);
  // robosuite's simplified Panda inertials (isotropic diagonals).
  EXPECT_DOUBLE_EQ(mass(*pa, "panda_link1"), 3.0);
  EXPECT_DOUBLE_EQ(mass(*pa, "panda_link7"), 0.5);
  EXPECT_DOUBLE_EQ(mass(*pa, "panda_hand"), 0.5);
  EXPECT_DOUBLE_EQ(mass(*pa, "panda_gripper"), 0.3);
  EXPECT_DOUBLE_EQ(mass(*pa, "panda_leftfinger"), 0.1);
  EXPECT_DOUBLE_EQ(mass(*pa, "panda_leftfinger_tip"), 0.01);
  const int l1 = mj_name2id(pa->model(), mjOBJ_BODY, "panda_link1");
  EXPECT_DOUBLE_EQ(pa->model()->body_ipos[3 * l1 + 2], -0.07);
  EXPECT_DOUBLE_EQ(pa->model()->body_inertia[3 * l1 + 1], 0.3);
  // Armature 5/(i+1), robosuite's damping and frictionloss; the fingers' own parameters.
  EXPECT_NEAR(pa->model()->dof_armature[dof(*pa, "panda_joint4")], 5.0 / 4.0, 1e-6);
  EXPECT_DOUBLE_EQ(pa->model()->dof_damping[dof(*pa, "panda_joint7")], 0.01);
  EXPECT_DOUBLE_EQ(pa->model()->dof_frictionloss[dof(*pa, "panda_joint2")], 0.1);
  EXPECT_DOUBLE_EQ(pa->model()->dof_damping[dof(*pa, "panda_finger_joint1")], 100.0);
  EXPECT_DOUBLE_EQ(pa->model()->dof_armature[dof(*pa, "panda_finger_joint1")], 1.0);
  EXPECT_DOUBLE_EQ(pa->model()->dof_frictionloss[dof(*pa, "panda_finger_joint2")], 1.0);
}

// The robot table's joint limits (used without MuJoCo, e.g. by mock_arm_node) are the MJCF's.
TEST(Models, RobotTableJointRangesAreTheModels) {
  for (const std::string robot : {"ur5e", "panda"}) {
    auto env = qs::make_env("door", robot, {}, QAVATAR_SIM_SOURCE_MODELS);
    const qs::RobotSpec& spec = qs::robot_spec(robot);
    ASSERT_EQ(spec.position_min.size(), spec.joints.size());
    ASSERT_EQ(spec.position_max.size(), spec.joints.size());
    ASSERT_EQ(spec.velocity_limit.size(), spec.joints.size());
    ASSERT_EQ(spec.ros2_joints.size(), spec.joints.size());
    const auto& ids = env->arm().joint_ids();
    for (size_t i = 0; i < ids.size(); ++i) {
      EXPECT_NEAR(env->model()->jnt_range[2 * ids[i]], spec.position_min[i], 1e-6)
          << spec.joints[i];
      EXPECT_NEAR(env->model()->jnt_range[2 * ids[i] + 1], spec.position_max[i], 1e-6)
          << spec.joints[i];
    }
  }
}

// robosuite's Robotiq: two position servos (kp 20, 0..0.8 rad, no force limit) on the two outer
// knuckles, and per side a fixed tendon (+1, -3, +1; stiffness 0.4; springlength 0.001) whose
// range is not enforced; no equality constraints.
TEST(Models, RobotiqTwoServosAndTwoSoftTendons) {
  auto ur = qs::make_env("door", "ur5e", {}, QAVATAR_SIM_SOURCE_MODELS);
  const mjModel* m = ur->model();
  EXPECT_EQ(m->neq, 0);
  int servos = 0;
  for (int a = 0; a < m->nu; ++a) {
    if (std::string(mj_id2name(m, mjOBJ_ACTUATOR, a)).rfind("robotiq", 0) != 0) continue;
    ++servos;
    EXPECT_DOUBLE_EQ(m->actuator_gainprm[a * mjNGAIN], 20.0);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a + 1], 0.8);
    EXPECT_FALSE(m->actuator_forcelimited[a]);
  }
  EXPECT_EQ(servos, 2);
  ASSERT_EQ(m->ntendon, 2);
  for (int t = 0; t < 2; ++t) {
    EXPECT_DOUBLE_EQ(m->tendon_stiffness[t], 0.4);
    EXPECT_DOUBLE_EQ(m->tendon_lengthspring[t], 0.001);
    EXPECT_FALSE(m->tendon_limited[t]);
    ASSERT_EQ(m->tendon_num[t], 3);
    const double coef[3] = {1, -3, 1};
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(m->wrap_prm[m->tendon_adr[t] + k], coef[k]);
  }
}

TEST(Models, MissingModelFileIsAConfigError) {
  try {
    qs::make_env("door", "ur5e", {}, "/nonexistent/models");
    FAIL() << "expected ConfigError";
  } catch (const qavatar_msgs::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/models/door_scene.xml"), std::string::npos)
        << e.what();
  }
}

TEST(Models, InvalidMjcfIsAConfigError) {
  const fs::path dir =
      fs::temp_directory_path() / ("qavatar_sim_bad_models_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::copy(QAVATAR_SIM_SOURCE_MODELS, dir);
  {
    std::ofstream out(dir / "ur5e.xml");
    out << "<mujoco><worldbody><body name=\"ur5e_base\"><geom type=\"sphere\" "
           "size=\"oops\"/></body></worldbody></mujoco>";
  }
  try {
    qs::make_env("door", "ur5e", {}, dir.string());
    FAIL() << "expected ConfigError";
  } catch (const qavatar_msgs::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("invalid MJCF"), std::string::npos) << e.what();
  }
  // A well-formed model that lacks a joint the arm needs: "expected ... found none".
  {
    std::ofstream out(dir / "ur5e.xml");
    out << "<mujoco><worldbody>"
           "<body name=\"ur5e_base\" pos=\"${base_pos}\"><body name=\"ur5e_flange\">${eef_bodies}"
           "</body></body></worldbody></mujoco>";
  }
  try {
    qs::make_env("door", "ur5e", {}, dir.string());
    FAIL() << "expected ConfigError";
  } catch (const qavatar_msgs::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("expected joint 'ur5e_shoulder_pan'"), std::string::npos)
        << e.what();
    std::printf("%s\n", e.what());
  }
  fs::remove_all(dir);
}
