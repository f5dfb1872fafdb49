// Task version 3 against robosuite v1.3.1 as the paper ran it: each test pins a fact of
// ../shared/reference/robosuite_v131.md (section in the test's comment) to the sheet's number
// or a value computed by hand.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>

#include "qavatar_sim/registry.hpp"
#include "qavatar_sim/tasks/door.hpp"
#include "qavatar_sim/tasks/wipe.hpp"

namespace qs = qavatar_sim;
using Eigen::Vector3d;

namespace {

std::unique_ptr<qs::SimEnv> make(const std::string& task, const std::string& robot,
                                 double noise = 0.02) {
  qs::TaskConfig c;
  c.initial_noise_rad = noise;
  return qs::make_env(task, robot, c, QAVATAR_SIM_SOURCE_MODELS);
}

template <class T>
std::unique_ptr<T> make_as(const std::string& task, const std::string& robot, double noise) {
  auto env = make(task, robot, noise);
  auto* t = dynamic_cast<T*>(env.get());
  EXPECT_NE(t, nullptr);
  env.release();
  return std::unique_ptr<T>(t);
}

Vector3d site(const qs::SimEnv& env, const char* name) {
  const int id = mj_name2id(env.model(), mjOBJ_SITE, name);
  EXPECT_GE(id, 0) << name;
  return Eigen::Map<const Vector3d>(env.data()->site_xpos + 3 * id);
}

size_t joint_vel_index(const qs::SimEnv& env, size_t joint) {
  const auto& names = env.spec().observation_space.names;
  const std::string want = "joint_vel_" + std::to_string(joint);
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == want) return i;
  ADD_FAILURE() << "no " << want;
  return 0;
}

// Every contact between two robot geoms (arm, gripper, tool) or between an arm link and anything.
std::vector<std::string> robot_contacts(const qs::SimEnv& env) {
  const mjModel* m = env.model();
  const mjData* d = env.data();
  const int base = mj_name2id(m, mjOBJ_BODY, env.robot().base_body.c_str());
  auto is_robot = [&](int geom) {
    for (int b = m->geom_bodyid[geom]; b > 0; b = m->body_parentid[b])
      if (b == base) return true;
    return false;
  };
  std::vector<std::string> out;
  for (int c = 0; c < d->ncon; ++c) {
    const int g1 = d->contact[c].geom1, g2 = d->contact[c].geom2;
    if (is_robot(g1) && is_robot(g2)) {
      const char* n1 = mj_id2name(m, mjOBJ_GEOM, g1);
      const char* n2 = mj_id2name(m, mjOBJ_GEOM, g2);
      out.push_back(std::string(n1 ? n1 : "?") + " / " + (n2 ? n2 : "?"));
    }
  }
  return out;
}

}  // namespace

// Section 2: kp = 0.03 x torque range, ki = 0.005 kp, kd = 0.001 kp (the sheet's gain table).
TEST(RobosuiteController, GainsAreTheDefaultControllers) {
  struct Row {
    const char* robot;
    size_t joint;
    double kp, ki, kd;
  };
  for (const Row& r : {Row{"panda", 0, 4.8, 0.024, 0.0048}, Row{"panda", 6, 0.72, 0.0036, 0.00072},
                       Row{"ur5e", 0, 9.0, 0.045, 0.009}, Row{"ur5e", 5, 1.68, 0.0084, 0.00168}}) {
    auto env = make("door", r.robot);
    const auto& c = env->arm().velocity_controller();
    EXPECT_NEAR(c.kp()[r.joint], r.kp, 1e-12) << r.robot << " joint " << r.joint + 1;
    EXPECT_NEAR(c.ki()[r.joint], r.ki, 1e-12) << r.robot << " joint " << r.joint + 1;
    EXPECT_NEAR(c.kd()[r.joint], r.kd, 1e-12) << r.robot << " joint " << r.joint + 1;
  }
}

// Section 2, "Replica response": a = +1 held on one joint from the rest pose (Wipe scene, no
// noise), read from the joint-velocity observation after 1, 5, 10 and 20 control steps.
TEST(RobosuiteController, HeldFullActionMatchesTheSheetsResponseTable) {
  struct Row {
    const char* robot;
    size_t joint;  // 0-based
    double v[4];   // after 1, 5, 10, 20 steps, rad/s
  };
  const Row rows[] = {{"ur5e", 0, {0.042, 0.22, 0.42, 0.65}},
                      {"ur5e", 1, {0.064, 0.30, 0.51, 0.64}},
                      {"ur5e", 3, {0.034, 0.18, 0.36, 0.62}},
                      {"panda", 0, {0.018, 0.10, 0.23, 0.47}},
                      {"panda", 3, {0.051, 0.25, 0.45, 0.62}}};
  const int at[4] = {1, 5, 10, 20};
  for (const Row& r : rows) {
    auto env = make("wipe", r.robot, 0.0);
    env->reset(0);
    std::vector<double> a(env->spec().action_space.dim(), 0.0);
    a[r.joint] = 1.0;
    const size_t vi = joint_vel_index(*env, r.joint);
    int k = 0;
    for (int step = 1; step <= 20; ++step) {
      const auto res = env->step(a);
      if (step == at[k]) {
        const double v = res.observation[vi];
        std::printf("%s j%zu after %2d steps: %.3f rad/s (sheet %.3f)\n", r.robot, r.joint + 1,
                    step, v, r.v[k]);
        EXPECT_NEAR(v, r.v[k], 0.2 * r.v[k]) << r.robot << " j" << r.joint + 1 << " step " << step;
        ++k;
      }
    }
  }
}

// Section 2: with a zero action the arm stays put (every joint within 0.01 rad of its start
// over 100 control steps), on every task and arm, from a noisy reset.
TEST(RobosuiteController, ZeroActionHoldsTheArm) {
  for (const auto& e : qs::env_table()) {
    auto env = make(e.task, e.robot);
    env->reset(3);
    std::vector<double> start;
    for (int a : env->arm().qpos_address()) start.push_back(env->data()->qpos[a]);
    const std::vector<double> zero(env->spec().action_space.dim(), 0.0);
    double worst = 0.0;
    for (int t = 0; t < 100; ++t) {
      env->step(zero);
      for (size_t i = 0; i < start.size(); ++i)
        worst =
            std::max(worst, std::abs(env->data()->qpos[env->arm().qpos_address()[i]] - start[i]));
    }
    std::printf("%s/%s: largest joint drift over 100 zero-action steps %.5f rad\n", e.task.c_str(),
                e.robot.c_str(), worst);
    EXPECT_LT(worst, 0.01) << e.task << "/" << e.robot;
  }
}

// Section 3: the gripper command starts at c = 0 every episode: Robotiq servos at 0.4 rad, Panda
// fingers at +-0.02 m, finger joints at robosuite's initial qpos.
TEST(RobosuiteGripper, CommandStartsAtZeroAndJointsAtTheInitialQpos) {
  for (const char* robot : {"ur5e", "panda"}) {
    auto env = make("door", robot);
    env->reset(0);
    std::vector<double> a(env->spec().action_space.dim(), 0.0);
    a.back() = 1.0;
    for (int t = 0; t < 3; ++t) env->step(a);  // move c away from 0, then a new episode
    env->reset(1);
    const auto* g = env->arm().gripper_controller();
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(g->position(), 0.0) << robot;
    const auto& spec = env->robot().gripper;
    const auto& adr = env->arm().gripper_qpos_address();
    for (size_t i = 0; i < adr.size(); ++i)
      EXPECT_DOUBLE_EQ(env->data()->qpos[adr[i]], spec.initial_qpos[i]) << robot << " " << i;
    env->step(std::vector<double>(env->spec().action_space.dim(), 0.0));  // g = 0 keeps c
    for (const auto& name : spec.actuators) {
      const int id = mj_name2id(env->model(), mjOBJ_ACTUATOR, name.c_str());
      const double want = std::string(robot) == "ur5e"
                              ? 0.4
                              : (name.find("finger1") != std::string::npos ? 0.02 : -0.02);
      EXPECT_NEAR(env->data()->ctrl[id], want, 1e-12) << name;
    }
  }
}

// Section 3 caution: the Robotiq linkage is stable (our armature and damping) and closes and
// opens: after a close and an open command the joint velocities settle.
TEST(RobosuiteGripper, RobotiqLinkageClosesOpensAndSettles) {
  auto env = make("door", "ur5e", 0.0);
  env->reset(0);
  std::vector<double> a(7, 0.0);
  const auto& adr = env->arm().gripper_qpos_address();
  const auto& vadr = env->arm().gripper_dof_address();
  a[6] = 1.0;
  for (int t = 0; t < 20; ++t) env->step(a);
  EXPECT_GT(env->data()->qpos[adr[0]], 0.6) << "driven knuckle closed";
  EXPECT_GT(env->data()->qpos[adr[3]], 0.6) << "second driven knuckle closed";
  a[6] = -1.0;
  for (int t = 0; t < 20; ++t) env->step(a);
  EXPECT_LT(env->data()->qpos[adr[0]], 0.1) << "opened";
  a[6] = 0.0;
  for (int t = 0; t < 20; ++t) env->step(a);
  double fastest = 0.0;
  for (int v : vadr) fastest = std::max(fastest, std::abs(env->data()->qvel[v]));
  std::printf("robotiq: fastest finger joint after settling %.4f rad/s\n", fastest);
  EXPECT_LT(fastest, 0.05);
}

// Section 3 caution: the linkage does not change the arm. The UR5e's response to a held a = +1
// on joints 1, 2 and 4 (Door scene, with the Robotiq) equals that of the same arm whose gripper
// joints are made rigid (armature 100, damping 1e4: the gripper a fixed payload of the same
// mass) within 3 % after 5, 10 and 20 control steps, and within 10 % after the first one, in
// which the fingers settle from robosuite's initial qpos outside their limits (measured: 4-6 %
// low). For the record it prints the response with robosuite's own zero armature and damping,
// which the oscillating linkage throws off by up to 40 % (and backwards after one step).
TEST(RobosuiteGripper, RobotiqDoesNotChangeTheArmsResponse) {
  auto response = [](size_t joint, double armature, double damping) {
    auto env = make("door", "ur5e", 0.0);
    if (armature >= 0) {
      for (int dof : env->arm().gripper_dof_address()) {
        env->model()->dof_armature[dof] = armature;
        env->model()->dof_damping[dof] = damping;
      }
    }
    env->reset(0);
    std::vector<double> a(7, 0.0), out;
    a[joint] = 1.0;
    const size_t vi = joint_vel_index(*env, joint);
    for (int t = 1; t <= 20; ++t) {
      const double v = env->step(a).observation[vi];
      if (t == 1 || t == 5 || t == 10 || t == 20) out.push_back(v);
    }
    return out;
  };
  for (size_t joint : {0, 1, 3}) {
    const auto ours = response(joint, -1, 0);
    const auto rigid = response(joint, 100.0, 1e4);
    const auto raw = response(joint, 0.0, 0.0);
    for (size_t k = 0; k < ours.size(); ++k) {
      std::printf(
          "ur5e j%zu read-out %zu: %.4f ours, %.4f rigid gripper, %.4f robosuite's "
          "undamped linkage\n",
          joint + 1, k, ours[k], rigid[k], raw[k]);
      const double tolerance = k == 0 ? 0.10 : 0.03;
      EXPECT_NEAR(ours[k], rigid[k], tolerance * std::abs(rigid[k]))
          << "j" << joint + 1 << " " << k;
    }
  }
}

// Section 4: the arm base at (x, 0, 0.912) on robosuite's mount; the rest-pose grip sites and
// hand quaternions of the sheet's replica table (noise-free) within 1 mm / 1e-3.
TEST(RobosuiteRobots, BaseHeightAndRestPoseGripSites) {
  struct Row {
    const char* task;
    const char* robot;
    double base_x;
    Vector3d eef;
    Eigen::Vector4d quat;  // w, x, y, z of the hand (Door only)
  };
  const Row rows[] = {
      {"door", "panda", -0.56, {-0.1028, 0.0000, 1.0110}, {0.00002, 0.99798, 0.00025, 0.06358}},
      {"door", "ur5e", -0.56, {-0.2262, -0.0245, 0.9817}, {0.00012, -0.99944, 0.02469, 0.02254}},
      {"wipe", "panda", -0.41, {0.0387, 0.0, 1.0775}, Eigen::Vector4d::Zero()},
      {"wipe", "ur5e", -0.41, {-0.0710, -0.0247, 1.0966}, Eigen::Vector4d::Zero()}};
  for (const Row& r : rows) {
    auto env = make(r.task, r.robot, 0.0);
    env->reset(0);
    const int base = mj_name2id(env->model(), mjOBJ_BODY, env->robot().base_body.c_str());
    const Vector3d b = Eigen::Map<const Vector3d>(env->data()->xpos + 3 * base);
    EXPECT_LT((b - Vector3d(r.base_x, 0, 0.912)).norm(), 1e-9) << r.task << "/" << r.robot;
    const Vector3d eef =
        Eigen::Map<const Vector3d>(env->data()->site_xpos + 3 * env->arm().eef_site());
    std::printf("%s/%s rest eef (%.4f, %.4f, %.4f), sheet (%.4f, %.4f, %.4f)\n", r.task, r.robot,
                eef[0], eef[1], eef[2], r.eef[0], r.eef[1], r.eef[2]);
    EXPECT_LT((eef - r.eef).norm(), 1e-3) << r.task << "/" << r.robot;
    if (r.quat.norm() > 0) {
      const Eigen::Map<const Eigen::Vector4d> q(env->data()->xquat + 4 * env->arm().hand_body());
      EXPECT_LT(std::min((q - r.quat).norm(), (q + r.quat).norm()), 1e-3)
          << r.task << "/" << r.robot << " hand quaternion " << q.transpose();
    }
  }
}

// Section 1: physics options.
TEST(RobosuitePhysics, OptionsAsBaseXml) {
  for (const auto& e : qs::env_table()) {
    auto env = make(e.task, e.robot);
    const mjOption& o = env->model()->opt;
    EXPECT_DOUBLE_EQ(o.timestep, 0.002);
    EXPECT_EQ(o.integrator, mjINT_EULER);
    EXPECT_EQ(o.cone, mjCONE_ELLIPTIC);
    EXPECT_DOUBLE_EQ(o.impratio, 20.0);
    EXPECT_DOUBLE_EQ(o.density, 1.2);
    EXPECT_DOUBLE_EQ(o.viscosity, 2e-5);
    EXPECT_EQ(qs::SimEnv::kSubsteps, 25);
  }
}

// Section 4: the arm collides with itself and with its mount as robosuite's do, yet at the rest
// pose, anywhere within +-3 sigma of the initial noise, no robot geom touches another (our
// primitives are not robosuite's meshes: the pairs that would are excluded in the models).
TEST(RobosuiteRobots, NoSelfContactAtTheRestPoseWithinThreeSigma) {
  for (const auto& e : qs::env_table()) {
    auto env = make(e.task, e.robot, 0.0);
    env->reset(0);
    const auto& adr = env->arm().qpos_address();
    const auto& rest = env->robot().rest_pose;
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<int> sign(0, 1);
    std::uniform_real_distribution<double> u(-0.06, 0.06);
    int touching = 0;
    std::set<std::string> pairs;
    for (int k = 0; k < 300; ++k) {
      for (size_t i = 0; i < adr.size(); ++i)  // corners of the 3-sigma box, then inside it
        env->data()->qpos[adr[i]] = rest[i] + (k < 150 ? (sign(rng) ? 0.06 : -0.06) : u(rng));
      env->forward();
      const auto c = robot_contacts(*env);
      if (!c.empty()) {
        ++touching;
        for (const auto& pair : c) pairs.insert(pair);
      }
    }
    for (const auto& pair : pairs) ADD_FAILURE() << e.task << "/" << e.robot << ": " << pair;
    EXPECT_EQ(touching, 0) << e.task << "/" << e.robot;
  }
  // The self-collision bits are on: two arm links may collide (contype 2, conaffinity 3).
  auto env = make("door", "ur5e");
  const int g = mj_name2id(env->model(), mjOBJ_GEOM, "ur5e_upper_arm_geom");
  EXPECT_EQ(env->model()->geom_contype[g] & env->model()->geom_conaffinity[g], 2);
}

// Section 5: the nominal placement (x offset 0.08, y offset 0, yaw -pi/2) puts the door body,
// the handle site, the hinge axis and the latch axis where the sheet's replica does (1 mm).
TEST(RobosuiteDoor, PartsAtTheNominalPlacement) {
  for (const char* robot : {"panda", "ur5e"}) {
    auto env = make_as<qs::DoorEnv>("door", robot, 0.0);
    env->reset(0);
    env->place_door(qs::DoorEnv::kRefX_m + 0.08, qs::DoorEnv::kRefY_m, -M_PI / 2);
    env->forward();
    const mjData* d = env->data();
    const Vector3d door = Eigen::Map<const Vector3d>(d->xpos + 3 * env->door_body());
    EXPECT_LT((door - Vector3d(-0.2000, -0.3502, 1.1000)).norm(), 1e-3) << door.transpose();
    const Vector3d handle = site(*env, "handle");
    EXPECT_LT((handle - Vector3d(-0.1501, -0.2502, 1.0750)).norm(), 1e-3) << handle.transpose();
    auto axis = [&](const char* joint, Vector3d* point, Vector3d* dir) {
      const int j = mj_name2id(env->model(), mjOBJ_JOINT, joint);
      *point = Eigen::Map<const Vector3d>(d->xanchor + 3 * j);
      *dir = Eigen::Map<const Vector3d>(d->xaxis + 3 * j);
    };
    Vector3d p, a;
    axis("door_hinge", &p, &a);
    EXPECT_LT((a - Vector3d(0, 0, 1)).norm(), 1e-6);
    EXPECT_LT((p.head<2>() - Eigen::Vector2d(-0.4550, -0.3504)).norm(), 1e-3) << p.transpose();
    axis("latch", &p, &a);
    EXPECT_LT(std::min((a - Vector3d(0, -1, 0)).norm(), (a + Vector3d(0, -1, 0)).norm()), 1e-3);
    // The latch axis (world -y) passes through (-0.025, -0.350, 1.075): its distance from it.
    const Vector3d q0(-0.025, -0.350, 1.075);
    EXPECT_LT((q0 - p).cross(a).norm(), 1e-3);
  }
}

namespace {

// The door alone: the handle held by a stiff servo at `handle` rad and +2 N m on the hinge for
// 5 s; returns the hinge angle reached. The arm holds still at its rest pose (zero command).
double door_under_torque(double handle) {
  auto env = make_as<qs::DoorEnv>("door", "ur5e", 0.0);
  env->reset(0);
  env->place_door(qs::DoorEnv::kRefX_m + 0.08, qs::DoorEnv::kRefY_m, -M_PI / 2);
  mjModel* m = env->model();
  mjData* d = env->data();
  d->qpos[env->latch_qpos_address()] = handle;
  mj_forward(m, d);
  const int hinge = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "door_hinge")];
  const int latch = env->latch_dof_address();
  double widest = 0.0;
  for (int k = 0; k < 2500; ++k) {  // 5 s of 2 ms steps
    mj_step1(m, d);
    env->arm().apply_control();
    d->qfrc_applied[latch] =
        -200.0 * (d->qpos[env->latch_qpos_address()] - handle) - 2.0 * d->qvel[latch];
    d->qfrc_applied[hinge] = 2.0;
    mj_step2(m, d);
    widest = std::max(widest, d->qpos[env->hinge_qpos_address()]);
  }
  return widest;
}

}  // namespace

// Section 5, "Latch": the handle at rest keeps the door shut (the tip meets the post), turned
// 1.3 rad either way it frees the door, which swings to its 0.4 rad limit.
TEST(RobosuiteDoor, LatchHoldsAtRestAndOpensTurnedEitherWay) {
  const double at_rest = door_under_torque(0.0);
  const double up = door_under_torque(1.3);
  const double down = door_under_torque(-1.3);
  std::printf("hinge after 5 s at +2 N m: handle 0 -> %.4f, +1.3 -> %.4f, -1.3 -> %.4f rad\n",
              at_rest, up, down);
  EXPECT_LT(at_rest, 0.05);
  EXPECT_GT(up, 0.39);
  EXPECT_GT(down, 0.39);
}

// Section 1: observations are taken after the last substep with no mj_forward after it: joint
// positions and velocities are the integrated ones, the end-effector position is from the last
// substep's kinematics (one 2 ms substep behind).
TEST(RobosuiteTiming, ObservationLagsTheIntegratedStateByOneSubstep) {
  auto env = make("door", "ur5e", 0.0);
  env->reset(0);
  std::vector<double> a(7, 0.0);
  a[0] = 1.0;
  qavatar_core::StepResult r;
  for (int t = 0; t < 10; ++t) r = env->step(a);
  const auto& names = env->spec().observation_space.names;
  size_t cos0 = 0, eef = 0;
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "joint_pos_cos_0") cos0 = i;
    if (names[i] == "eef_pos_x") eef = i;
  }
  EXPECT_DOUBLE_EQ(r.observation[cos0], std::cos(env->data()->qpos[env->arm().qpos_address()[0]]));
  const Vector3d observed(r.observation[eef], r.observation[eef + 1], r.observation[eef + 2]);
  env->forward();
  const Vector3d now =
      Eigen::Map<const Vector3d>(env->data()->site_xpos + 3 * env->arm().eef_site());
  // The arm turns at ~0.4 rad/s about the base, the grip site ~0.3 m out: ~0.25 mm per substep.
  const double lag = (now - observed).norm();
  std::printf("eef observation lag: %.6f m\n", lag);
  EXPECT_GT(lag, 1e-5);
  EXPECT_LT(lag, 2e-3);
}

// Section 6: the wiping tool's face is 0.03 from the hand along its z, the force sensor site
// 0.015, and the four corner spheres span 0.12 x 0.05 around the face centre.
TEST(RobosuiteWipe, ToolFaceCornersAndSensorSite) {
  for (const char* robot : {"panda", "ur5e"}) {
    auto env = make_as<qs::WipeEnv>("wipe", robot, 0.0);
    env->reset(0);
    const mjData* d = env->data();
    const int hand = env->arm().hand_body();
    const Vector3d hp = Eigen::Map<const Vector3d>(d->xpos + 3 * hand);
    const Eigen::Matrix3d hr =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * hand);
    EXPECT_LT((hr.transpose() * (site(*env, "wipe_site") - hp) - Vector3d(0, 0, 0.03)).norm(),
              1e-9);
    EXPECT_LT((hr.transpose() * (site(*env, "ft_site") - hp) - Vector3d(0, 0, 0.015)).norm(), 1e-9);
    double centre[3], n[3];
    env->pad_face(centre, n);
    EXPECT_LT((Eigen::Map<Vector3d>(centre) - site(*env, "wipe_site")).norm(), 1e-9);
    EXPECT_LT((Eigen::Map<Vector3d>(n) + hr.col(2)).norm(), 1e-9) << "normal toward the hand";
    auto corner = [&](int i) {
      return Vector3d(Eigen::Map<const Vector3d>(
          d->geom_xpos +
          3 * mj_name2id(env->model(), mjOBJ_GEOM, ("wipe_corner" + std::to_string(i)).c_str())));
    };
    EXPECT_NEAR((corner(1) - corner(2)).norm(), 0.12, 1e-9);
    EXPECT_NEAR((corner(4) - corner(2)).norm(), 0.05, 1e-9);
    EXPECT_NEAR(env->model()->body_mass[mj_name2id(env->model(), mjOBJ_BODY, "wipe_tool")], 0.03,
                1e-12);
  }
}
