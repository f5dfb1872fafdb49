// The version-2 factors of the task-version-3 ablation (issue 20): each task parameter switches
// exactly its part of the model to task version 2's, and the default is version 3 throughout.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_sim/registry.hpp"

namespace qs = qavatar_sim;

namespace {

std::unique_ptr<qs::SimEnv> make(const std::string& task, const std::string& robot,
                                 qs::TaskConfig c = {}) {
  c.initial_noise_rad = 0.0;
  return qs::make_env(task, robot, c, QAVATAR_SIM_SOURCE_MODELS);
}

int joint(const qs::SimEnv& env, const char* name) {
  const int j = mj_name2id(env.model(), mjOBJ_JOINT, name);
  EXPECT_GE(j, 0) << name;
  return j;
}

double qpos(const qs::SimEnv& env, const char* name) {
  return env.data()->qpos[env.model()->jnt_qposadr[joint(env, name)]];
}

// Geoms of the robot class: contype 2 (robot links, gripper, tool) with the given conaffinity.
int robot_geoms_with_conaffinity(const mjModel* m, int conaffinity) {
  int n = 0;
  for (int g = 0; g < m->ngeom; ++g)
    n += m->geom_contype[g] == 2 && m->geom_conaffinity[g] == conaffinity;
  return n;
}

qs::TaskConfig with(qs::PartModel qs::TaskConfig::*part) {
  qs::TaskConfig c;
  c.*part = qs::PartModel::kVersion2;
  return c;
}

}  // namespace

TEST(Version2Factors, ParametersSelectEachPartAndRejectOtherValues) {
  for (const char* key : {"gripper_model", "door_model", "contact_model"}) {
    qavatar_msgs::Parameters p("test");
    qs::declare_task_parameters(p, "env.");
    const qs::TaskConfig d = qs::task_config_from_parameters(p, "env.");
    EXPECT_EQ(d.gripper_model, qs::PartModel::kRobosuite);
    EXPECT_EQ(d.door_model, qs::PartModel::kRobosuite);
    EXPECT_EQ(d.contact_model, qs::PartModel::kRobosuite);
    p.set_override(std::string("env.") + key + ":=v2");
    const qs::TaskConfig c = qs::task_config_from_parameters(p, "env.");
    const std::string k = key;
    EXPECT_EQ(c.gripper_model == qs::PartModel::kVersion2, k == "gripper_model");
    EXPECT_EQ(c.door_model == qs::PartModel::kVersion2, k == "door_model");
    EXPECT_EQ(c.contact_model == qs::PartModel::kVersion2, k == "contact_model");
    std::string error;
    try {
      p.set_override(std::string("env.") + key + ":=v1");
    } catch (const qavatar_msgs::ConfigError& e) {
      error = e.what();
    }
    EXPECT_NE(error.find(std::string("env.") + key), std::string::npos) << error;
  }
  EXPECT_STREQ(qs::part_model_name(qs::PartModel::kVersion2), "v2");
  EXPECT_STREQ(qs::part_model_name(qs::PartModel::kRobosuite), "robosuite");
}

TEST(Version2Factors, ContactModelSwitchesConeImpratioAirAndSelfCollisionOnly) {
  for (const char* task : {"door", "wipe"}) {
    auto v3 = make(task, "ur5e");
    auto v2 = make(task, "ur5e", with(&qs::TaskConfig::contact_model));
    EXPECT_EQ(v3->model()->opt.cone, mjCONE_ELLIPTIC) << task;
    EXPECT_DOUBLE_EQ(v3->model()->opt.impratio, 20.0);
    EXPECT_DOUBLE_EQ(v3->model()->opt.density, 1.2);
    EXPECT_DOUBLE_EQ(v3->model()->opt.viscosity, 2e-5);
    EXPECT_EQ(v2->model()->opt.cone, mjCONE_PYRAMIDAL) << task;
    EXPECT_DOUBLE_EQ(v2->model()->opt.impratio, 1.0);
    EXPECT_DOUBLE_EQ(v2->model()->opt.density, 0.0);
    EXPECT_DOUBLE_EQ(v2->model()->opt.viscosity, 0.0);
    // Self-collision: version 3's robot geoms accept robot geoms (conaffinity 3), version 2's
    // do not (1); the same geoms either way.
    const int links = robot_geoms_with_conaffinity(v3->model(), 3);
    EXPECT_GT(links, 10) << task;
    EXPECT_EQ(robot_geoms_with_conaffinity(v2->model(), 3), 0) << task;
    EXPECT_EQ(robot_geoms_with_conaffinity(v2->model(), 1),
              links + robot_geoms_with_conaffinity(v3->model(), 1));
    EXPECT_EQ(v2->model()->ngeom, v3->model()->ngeom);
    EXPECT_EQ(v2->model()->nbody, v3->model()->nbody);
  }
}

TEST(Version2Factors, DoorModelIsVersion2sOneWayLatchAndShorterHinge) {
  auto v3 = make("door", "ur5e");
  auto v2 = make("door", "ur5e", with(&qs::TaskConfig::door_model));
  const int h3 = joint(*v3, "door_hinge"), h2 = joint(*v2, "door_hinge");
  EXPECT_DOUBLE_EQ(v3->model()->jnt_range[2 * h3 + 1], 0.4);
  EXPECT_DOUBLE_EQ(v2->model()->jnt_range[2 * h2 + 1], 0.35);
  const int l3 = joint(*v3, "latch"), l2 = joint(*v2, "latch");
  EXPECT_DOUBLE_EQ(v3->model()->jnt_range[2 * l3 + 1], 1.57) << "v3: the latch turns both ways";
  EXPECT_DOUBLE_EQ(v2->model()->jnt_range[2 * l2 + 1], 0.1) << "v2: it turns one way";
  // The same placement code, another geometry: version 2's frame has no 0.22 offset, so the
  // handle sits elsewhere at the same sampled pose.
  v3->reset(3);
  v2->reset(3);
  const int s3 = mj_name2id(v3->model(), mjOBJ_SITE, "handle");
  const int s2 = mj_name2id(v2->model(), mjOBJ_SITE, "handle");
  double d = 0;
  for (int k = 0; k < 3; ++k)
    d += std::pow(v3->data()->site_xpos[3 * s3 + k] - v2->data()->site_xpos[3 * s2 + k], 2);
  EXPECT_GT(std::sqrt(d), 0.05);
  // The arm and gripper are version 3's.
  EXPECT_EQ(mj_name2id(v2->model(), mjOBJ_ACTUATOR, "robotiq_finger_1"),
            mj_name2id(v3->model(), mjOBJ_ACTUATOR, "robotiq_finger_1"));
  EXPECT_EQ(v2->model()->opt.cone, mjCONE_ELLIPTIC);
}

TEST(Version2Factors, GripperModelIsVersion2sCoupledRobotiqAndSofterPanda) {
  auto v3 = make("door", "ur5e");
  auto v2 = make("door", "ur5e", with(&qs::TaskConfig::gripper_model));
  EXPECT_EQ(v3->model()->neq, 0) << "v3: the tendons couple the Robotiq, no equalities";
  EXPECT_EQ(v2->model()->neq, 5) << "v2: five joint equalities follow one servo";
  const int servo = mj_name2id(v2->model(), mjOBJ_ACTUATOR, "robotiq_servo");
  ASSERT_GE(servo, 0);
  EXPECT_DOUBLE_EQ(v2->model()->actuator_gainprm[servo * mjNGAIN], 5.0);
  EXPECT_EQ(v2->spec().observation_space.dim(), v3->spec().observation_space.dim());
  EXPECT_EQ(v2->spec().action_space.dim(), v3->spec().action_space.dim());
  // Version 2 reset the gripper half open; closing (a = +1) drives the servo joint toward
  // 0.8 and the equalities take the inner finger to minus the same angle.
  v2->reset(0);
  EXPECT_NEAR(qpos(*v2, "robotiq_left_outer_knuckle"), 0.4, 1e-9);
  std::vector<double> close(v2->spec().action_space.dim(), 0.0);
  close.back() = 1.0;
  for (int i = 0; i < 40; ++i) v2->step(close);
  const double driven = qpos(*v2, "robotiq_left_outer_knuckle");
  EXPECT_GT(driven, 0.6);
  EXPECT_NEAR(qpos(*v2, "robotiq_left_inner_finger"), -driven, 0.05);
  EXPECT_NEAR(qpos(*v2, "robotiq_right_outer_knuckle"), driven, 0.05);

  auto panda3 = make("door", "panda");
  auto panda2 = make("door", "panda", with(&qs::TaskConfig::gripper_model));
  const int f3 = mj_name2id(panda3->model(), mjOBJ_ACTUATOR, "panda_finger1_servo");
  const int f2 = mj_name2id(panda2->model(), mjOBJ_ACTUATOR, "panda_finger1_servo");
  EXPECT_DOUBLE_EQ(panda3->model()->actuator_gainprm[f3 * mjNGAIN], 1000.0);
  EXPECT_DOUBLE_EQ(panda2->model()->actuator_gainprm[f2 * mjNGAIN], 200.0);
  panda2->reset(0);
  EXPECT_NEAR(qpos(*panda2, "panda_finger_joint1"), 0.02, 1e-9);
}

TEST(Version2Factors, AllFourTogetherRunAndStayFinite) {
  qs::TaskConfig c;
  c.arm_controller = qs::ArmController::kStiffClipped;
  c.gripper_model = c.door_model = c.contact_model = qs::PartModel::kVersion2;
  for (const char* robot : {"ur5e", "panda"}) {
    auto env = make("door", robot, c);
    env->reset(1);
    std::vector<double> a(env->spec().action_space.dim(), 0.3);
    for (int i = 0; i < 100; ++i) {
      const auto r = env->step(a);
      for (double v : r.observation) ASSERT_TRUE(std::isfinite(v)) << robot << " step " << i;
    }
  }
}
