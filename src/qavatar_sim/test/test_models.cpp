// Models: forward kinematics against the DH tables (<= 1 mm at 20 random configurations),
// published masses, and the errors for missing or invalid MJCF.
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

namespace {

Matrix4d rot_x(double a) {
  Matrix4d t = Matrix4d::Identity();
  t(1, 1) = std::cos(a);
  t(1, 2) = -std::sin(a);
  t(2, 1) = std::sin(a);
  t(2, 2) = std::cos(a);
  return t;
}
Matrix4d rot_z(double a) {
  Matrix4d t = Matrix4d::Identity();
  t(0, 0) = std::cos(a);
  t(0, 1) = -std::sin(a);
  t(1, 0) = std::sin(a);
  t(1, 1) = std::cos(a);
  return t;
}
Matrix4d trans(double x, double y, double z) {
  Matrix4d t = Matrix4d::Identity();
  t(0, 3) = x;
  t(1, 3) = y;
  t(2, 3) = z;
  return t;
}

// UR5e, standard DH: T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); returns base -> flange (frame 6).
Matrix4d ur5e_dh(const std::vector<double>& q) {
  const double d[6] = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  const double a[6] = {0, -0.425, -0.3922, 0, 0, 0};
  const double alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  Matrix4d t = Matrix4d::Identity();
  for (int i = 0; i < 6; ++i)
    t = t * rot_z(q[i]) * trans(0, 0, d[i]) * trans(a[i], 0, 0) * rot_x(alpha[i]);
  return t;
}

// Panda, modified (Craig) DH: T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(q_i) Tz(d_i); flange d = 0.107.
Matrix4d panda_dh(const std::vector<double>& q) {
  const double a[7] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088};
  const double d[7] = {0.333, 0, 0.316, 0, 0.384, 0, 0};
  const double alpha[7] = {0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2};
  Matrix4d t = Matrix4d::Identity();
  for (int i = 0; i < 7; ++i)
    t = t * rot_x(alpha[i]) * trans(a[i], 0, 0) * rot_z(q[i]) * trans(0, 0, d[i]);
  return t * trans(0, 0, 0.107);
}

// Base -> flange pose in the model (flange site; base body frame).
Matrix4d model_fk(qs::SimEnv& env, const std::vector<double>& q) {
  mjModel* m = env.model();
  mjData* d = env.data();
  for (size_t i = 0; i < q.size(); ++i) d->qpos[env.arm().qpos_address()[i]] = q[i];
  mj_kinematics(m, d);
  const int base = mj_name2id(m, mjOBJ_BODY, env.robot().base_body.c_str());
  const int site = mj_name2id(m, mjOBJ_SITE, "flange");
  Matrix4d tb = Matrix4d::Identity(), ts = Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      tb(r, c) = d->xmat[9 * base + 3 * r + c];
      ts(r, c) = d->site_xmat[9 * site + 3 * r + c];
    }
    tb(r, 3) = d->xpos[3 * base + r];
    ts(r, 3) = d->site_xpos[3 * site + r];
  }
  return tb.inverse() * ts;
}

void check_fk(const std::string& robot, const Matrix4d& base_dh_to_model,
              Matrix4d (*dh)(const std::vector<double>&)) {
  auto env = qs::make_env("door", robot, {}, QAVATAR_SIM_SOURCE_MODELS);
  const mjModel* m = env->model();
  std::mt19937_64 rng(123);
  double worst_mm = 0.0;
  Matrix3d first_offset = Matrix3d::Zero();
  for (int k = 0; k < 20; ++k) {
    std::vector<double> q;
    for (int j : env->arm().joint_ids()) {
      std::uniform_real_distribution<double> u(std::max(m->jnt_range[2 * j], -M_PI),
                                               std::min(m->jnt_range[2 * j + 1], M_PI));
      q.push_back(u(rng));
    }
    const Matrix4d expected = base_dh_to_model * dh(q);
    const Matrix4d actual = model_fk(*env, q);
    const double err_mm = 1000.0 * (expected.block<3, 1>(0, 3) - actual.block<3, 1>(0, 3)).norm();
    worst_mm = std::max(worst_mm, err_mm);
    EXPECT_LE(err_mm, 1.0) << robot << " configuration " << k;
    // The flange orientation differs from the DH tool frame by one constant rotation.
    const Matrix3d offset = expected.block<3, 3>(0, 0).transpose() * actual.block<3, 3>(0, 0);
    if (k == 0) first_offset = offset;
    EXPECT_LE((offset - first_offset).norm(), 1e-6) << robot << " configuration " << k;
  }
  std::printf("%s: worst FK position error %.6f mm over 20 configurations\n", robot.c_str(),
              worst_mm);
}

}  // namespace

TEST(Kinematics, Ur5eMatchesStandardDh) {
  // The model's base is the DH base turned by pi about z (ROS-Industrial convention).
  check_fk("ur5e", rot_z(M_PI), &ur5e_dh);
}

TEST(Kinematics, PandaMatchesModifiedDh) { check_fk("panda", Matrix4d::Identity(), &panda_dh); }

TEST(Kinematics, DetectsAWrongOffset) {
  // The check itself is sensitive: a 2 mm change of d4 is caught.
  std::vector<double> q = {0.3, -1.0, 1.2, -0.5, 0.7, 0.1};
  auto env = qs::make_env("door", "ur5e", {}, QAVATAR_SIM_SOURCE_MODELS);
  env->model()->body_pos[3 * mj_name2id(env->model(), mjOBJ_BODY, "ur5e_wrist_2") + 1] += 0.002;
  const Matrix4d expected = rot_z(M_PI) * ur5e_dh(q);
  const Matrix4d actual = model_fk(*env, q);
  EXPECT_GT(1000.0 * (expected.block<3, 1>(0, 3) - actual.block<3, 1>(0, 3)).norm(), 1.0);
}

TEST(Models, PublishedMasses) {
  auto ur = qs::make_env("door", "ur5e", {}, QAVATAR_SIM_SOURCE_MODELS);
  auto mass = [](qs::SimEnv& e, const char* body) {
    return e.model()->body_mass[mj_name2id(e.model(), mjOBJ_BODY, body)];
  };
  EXPECT_DOUBLE_EQ(mass(*ur, "ur5e_upper_arm"), 8.393);
  EXPECT_DOUBLE_EQ(mass(*ur, "ur5e_wrist_3"), 0.1889);
  const int ua = mj_name2id(ur->model(), mjOBJ_BODY, "ur5e_upper_arm");
  EXPECT_DOUBLE_EQ(ur->model()->body_inertia[3 * ua], 0.133886);
  EXPECT_DOUBLE_EQ(ur->model()->body_ipos[3 * ua + 2], 0.2125);
  auto pa = qs::make_env("door", "panda", {}, QAVATAR_SIM_SOURCE_MODELS);
  EXPECT_DOUBLE_EQ(mass(*pa, "panda_link1"), 4.9707);
  EXPECT_DOUBLE_EQ(mass(*pa, "panda_link7"), 0.7355);
  EXPECT_DOUBLE_EQ(mass(*pa, "panda_hand"), 0.73);
  EXPECT_DOUBLE_EQ(mass(*pa, "panda_leftfinger"), 0.015);
  // Armature 5/(i+1) and robosuite damping.
  const int j4 = mj_name2id(pa->model(), mjOBJ_JOINT, "panda_joint4");
  EXPECT_NEAR(pa->model()->dof_armature[pa->model()->jnt_dofadr[j4]], 5.0 / 4.0, 1e-9);
  const int j7 = mj_name2id(pa->model(), mjOBJ_JOINT, "panda_joint7");
  EXPECT_DOUBLE_EQ(pa->model()->dof_damping[pa->model()->jnt_dofadr[j7]], 0.01);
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

TEST(Models, RobotiqSixJointsOneActuator) {
  auto ur = qs::make_env("door", "ur5e", {}, QAVATAR_SIM_SOURCE_MODELS);
  ur->reset(0);
  // Close the gripper and let the coupling settle: every joint follows the driver.
  std::vector<double> a(7, 0.0);
  a[6] = 1.0;
  for (int i = 0; i < 20; ++i) ur->step(a);
  const mjData* d = ur->data();
  const auto& adr = ur->arm().gripper_qpos_address();
  const double theta = d->qpos[adr[0]];
  EXPECT_GT(theta, 0.6);
  const double sign[6] = {1, 1, -1, 1, 1, -1};
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(d->qpos[adr[i]], sign[i] * theta, 0.02) << "gripper joint " << i;
  int robotiq_actuators = 0;
  for (int a_id = 0; a_id < ur->model()->nu; ++a_id) {
    if (std::string(mj_id2name(ur->model(), mjOBJ_ACTUATOR, a_id)).rfind("robotiq", 0) == 0)
      ++robotiq_actuators;
  }
  EXPECT_EQ(robotiq_actuators, 1);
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
    out << "<mujoco><worldbody><geom name=\"pedestal\" type=\"sphere\" size=\"0.1\" "
           "pos=\"${pedestal_pos}\"/>"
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
