// Door as robosuite composes it: world poses of its parts against the hand derivation in
// src/qavatar_sim/README.md, rewards, the latch, and a scripted opening through the joint-velocity
// controller (no applied forces) at the four extreme placements, for both arms.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "arm_ik.hpp"
#include "qavatar_sim/registry.hpp"
#include "qavatar_sim/tasks/door.hpp"

namespace qs = qavatar_sim;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

std::unique_ptr<qs::DoorEnv> make_door(const std::string& robot) {
  auto env = qs::make_env("door", robot, {}, QAVATAR_SIM_SOURCE_MODELS);
  auto* door = dynamic_cast<qs::DoorEnv*>(env.get());
  EXPECT_NE(door, nullptr);
  env.release();
  return std::unique_ptr<qs::DoorEnv>(door);
}

Vector3d site_pos(const qs::SimEnv& env, const char* name) {
  return Eigen::Map<const Vector3d>(env.data()->site_xpos +
                                    3 * mj_name2id(env.model(), mjOBJ_SITE, name));
}
Vector3d body_pos(const qs::SimEnv& env, const char* name) {
  return Eigen::Map<const Vector3d>(env.data()->xpos +
                                    3 * mj_name2id(env.model(), mjOBJ_BODY, name));
}
Vector3d joint_anchor(const qs::SimEnv& env, const char* name) {
  return Eigen::Map<const Vector3d>(env.data()->xanchor +
                                    3 * mj_name2id(env.model(), mjOBJ_JOINT, name));
}
Vector3d joint_axis(const qs::SimEnv& env, const char* name) {
  return Eigen::Map<const Vector3d>(env.data()->xaxis +
                                    3 * mj_name2id(env.model(), mjOBJ_JOINT, name));
}

// The frame's turn inside the door object: the angle of robosuite's quaternion (0.707388, 0, 0,
// -0.706825) about z (-89.95 degrees).
const double kFrameTurn = 2.0 * std::atan2(-0.706825, 0.707388);

// The four extreme placements of robosuite's sampler: x offset 0.07 / 0.09, yaw -pi/2 and
// -pi/2 - 0.25 (y offset 0).
struct Placement {
  double dx, yaw;
};
const Placement kExtremes[] = {
    {0.07, -M_PI / 2}, {0.09, -M_PI / 2}, {0.07, -M_PI / 2 - 0.25}, {0.09, -M_PI / 2 - 0.25}};

void place(qs::DoorEnv& env, const Placement& p) {
  env.place_door(qs::DoorEnv::kRefX_m + p.dx, qs::DoorEnv::kRefY_m, p.yaw);
  env.forward();
}

}  // namespace

// The derivation (README): inside the root the frame stands at (0, 0.22, 0) turned by phi0 =
// kFrameTurn (c0 = cos phi0, s0 = sin phi0); the door body at frame x 0.3, the hinge axis at
// frame x 0.555, the latch anchor at door-local (-0.175, 0, -0.025), the handle site at
// latch-local (0.125, -0.10, 0). In root coordinates (yaw 0):
//   door body   r = (0.3 c0,                 0.22 + 0.3 s0,            0)
//   hinge axis  r = (0.555 c0,               0.22 + 0.555 s0),         vertical
//   latch       r = (0.125 c0,               0.22 + 0.125 s0,          -0.025), axis (-s0, c0, 0)
//   handle site r = (0.25 c0 + 0.10 s0,      0.22 + 0.25 s0 - 0.10 c0, -0.025)
// and world = (x, y, 1.1) + Rz(yaw) r.
TEST(DoorScene, PartsStandWhereTheDerivationPutsThem) {
  auto env = make_door("panda");
  env->reset(0);
  const double c0 = std::cos(kFrameTurn), s0 = std::sin(kFrameTurn);
  for (const auto& p : kExtremes) {
    place(*env, p);
    const Vector3d root(qs::DoorEnv::kRefX_m + p.dx, qs::DoorEnv::kRefY_m, 1.1);
    const Matrix3d rz = Eigen::AngleAxisd(p.yaw, Vector3d::UnitZ()).toRotationMatrix();
    auto world = [&](double x, double y, double z) { return Vector3d(root + rz * Vector3d(x, y, z)); };
    SCOPED_TRACE("dx " + std::to_string(p.dx) + " yaw " + std::to_string(p.yaw));
    EXPECT_LT((body_pos(*env, "door") - world(0.3 * c0, 0.22 + 0.3 * s0, 0)).norm(), 1e-6);
    EXPECT_LT((site_pos(*env, "handle") -
               world(0.25 * c0 + 0.10 * s0, 0.22 + 0.25 * s0 - 0.10 * c0, -0.025))
                  .norm(),
              1e-6);
    const Vector3d hinge = joint_anchor(*env, "door_hinge");
    EXPECT_LT((hinge.head<2>() - world(0.555 * c0, 0.22 + 0.555 * s0, 0).head<2>()).norm(), 1e-6);
    EXPECT_LT((joint_axis(*env, "door_hinge") - Vector3d(0, 0, 1)).norm(), 1e-6);
    EXPECT_LT((joint_anchor(*env, "latch") - world(0.125 * c0, 0.22 + 0.125 * s0, -0.025)).norm(),
              1e-6);
    EXPECT_LT((joint_axis(*env, "latch") - rz * Vector3d(-s0, c0, 0)).norm(), 1e-6);
    // The object's bottom stands on the table top.
    EXPECT_NEAR(site_pos(*env, "door_bottom")[2], 0.8, 1e-9);
  }
  // The sheet's root-frame figures (robosuite_v131.md section 5, yaw 0), to its 0.1 mm.
  const Vector3d handle_r(0.25 * c0 + 0.10 * s0, 0.22 + 0.25 * s0 - 0.10 * c0, -0.025);
  EXPECT_LT((handle_r - Vector3d(-0.0998, -0.0301, -0.025)).norm(), 1e-4);
  EXPECT_LT((Vector3d(0.555 * c0, 0.22 + 0.555 * s0, 0) - Vector3d(0.00044, -0.335, 0)).norm(), 1e-4);
  // The table is to the arm's right: its top centre at (-0.2, -0.35, 0.8).
  const int top = mj_name2id(env->model(), mjOBJ_GEOM, "door_table_top");
  EXPECT_NEAR(env->data()->geom_xpos[3 * top + 1], -0.35, 1e-12);
  EXPECT_NEAR(env->data()->geom_xpos[3 * top + 2] + env->model()->geom_size[3 * top + 2], 0.8,
              1e-12);
}

class DoorTest : public ::testing::TestWithParam<std::string> {};

TEST_P(DoorTest, HandleTurnedByQuarterPiGivesAnEighth) {
  auto env = make_door(GetParam());
  env->reset(4);
  for (double angle : {-M_PI / 4, 0.1}) {
    env->data()->qpos[env->latch_qpos_address()] = angle;
    env->forward();
    const auto e = env->evaluate();
    EXPECT_NEAR(e.metrics.at("handle_reward"), 0.25 * std::abs(angle) / (M_PI / 2), 1e-12);
    EXPECT_NEAR(e.reward, e.metrics.at("reach_reward") + e.metrics.at("handle_reward"), 1e-12);
    EXPECT_FALSE(e.success);
  }
}

TEST_P(DoorTest, GripSiteAtTheHandleGivesTheFullReachTerm) {
  auto env = make_door(GetParam());
  env->reset(4);
  const Vector3d grip = site_pos(*env, "grip_site");
  const Vector3d handle = site_pos(*env, "handle");
  const int root = mj_name2id(env->model(), mjOBJ_BODY, "door_root");
  for (int k = 0; k < 3; ++k) env->model()->body_pos[3 * root + k] += grip[k] - handle[k];
  env->forward();
  const auto e = env->evaluate();
  EXPECT_LT(e.metrics.at("handle_distance"), 1e-9);
  EXPECT_NEAR(e.metrics.at("reach_reward"), 0.25, 1e-9);
}

TEST_P(DoorTest, HingePastPointThreeIsSuccessWithRewardOne) {
  auto env = make_door(GetParam());
  env->reset(4);
  env->data()->qpos[env->hinge_qpos_address()] = 0.29;
  env->forward();
  EXPECT_FALSE(env->evaluate().success);
  EXPECT_LT(env->evaluate().reward, 0.6);
  env->data()->qpos[env->hinge_qpos_address()] = 0.31;
  env->forward();
  const auto e = env->evaluate();
  EXPECT_TRUE(e.success);
  EXPECT_DOUBLE_EQ(e.reward, 1.0);
  EXPECT_FALSE(e.terminated);  // Door does not end on success
}

TEST_P(DoorTest, DoorPosIsTheDoorBodyAndMovesAsTheDoorSwings) {
  auto env = make_door(GetParam());
  env->reset(2);
  const auto closed = env->observation();
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(closed[k], env->data()->xpos[3 * env->door_body() + k], 1e-12);
  env->data()->qpos[env->hinge_qpos_address()] = 0.35;
  env->forward();
  const auto open = env->observation();
  // The door body's origin is 0.255 m from the hinge axis: it moves by the chord.
  EXPECT_NEAR(std::hypot(open[0] - closed[0], open[1] - closed[1]), 2 * 0.255 * std::sin(0.35 / 2),
              1e-6);
  // ... toward the arm's base line (y = 0): the door opens toward the robot.
  EXPECT_GT(open[1], closed[1]);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(open[6 + k] - closed[6 + k], open[k] - closed[k], 1e-9);
}

// The latch holds the door against a pull until the handle is turned past the bolt's clearance.
TEST_P(DoorTest, DoorSwingsOnlyAfterTheHandleIsTurned) {
  auto env = make_door(GetParam());
  env->reset(4);
  const mjModel* m = env->model();
  const int hinge_dof = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "door_hinge")];
  // Away from the arm, so that only the latch can hold the door.
  env->place_door(qs::DoorEnv::kRefX_m + 0.08, qs::DoorEnv::kRefY_m - 1.0, -M_PI / 2);
  env->forward();
  const std::vector<double> zero(env->spec().action_space.dim(), 0.0);
  env->data()->qfrc_applied[hinge_dof] = 2.0;  // 2 N m opening the door
  for (int t = 0; t < 20; ++t) env->step(zero);
  EXPECT_LT(env->data()->qpos[env->hinge_qpos_address()], 0.05) << "the latch must hold the door";
  EXPECT_GT(env->data()->qpos[env->latch_qpos_address()], -0.1);
  // Turn the handle (-2 N m against the 1 N m/rad spring: it settles near -1.5 rad).
  env->data()->qfrc_applied[env->latch_dof_address()] = -2.0;
  bool success = false;
  for (int t = 0; t < 60 && !success; ++t) success = env->step(zero).info.success;
  EXPECT_LT(env->data()->qpos[env->latch_qpos_address()], -1.2);
  EXPECT_TRUE(success) << "hinge " << env->data()->qpos[env->hinge_qpos_address()];
}

// At rest the gripper is far from the handle and a motionless arm collects little. At the
// nominal placement the distance is the sheet's rest grip site to its handle site (section 4 and
// 5 replica figures: Panda 0.2626 m, UR5e 0.2558 m); a motionless arm earns the reach term
// 0.25 (1 - tanh(10 d)) (0.0025-0.0034 per step) plus the handle term of a latch that creeps,
// through MuJoCo's soft frictionloss, to where its 1 N m/rad spring balances its own weight
// (0.1 kg x 9.81 x 0.01776 m = 0.0174 rad): a return of a few units against the 1000 of a door
// held open.
TEST_P(DoorTest, RestPoseIsFarFromTheHandleAndAMotionlessArmScoresLittle) {
  qs::TaskConfig quiet;
  quiet.initial_noise_rad = 0.0;
  auto env = std::unique_ptr<qs::DoorEnv>(dynamic_cast<qs::DoorEnv*>(
      qs::make_env("door", GetParam(), quiet, QAVATAR_SIM_SOURCE_MODELS).release()));
  ASSERT_NE(env, nullptr);
  env->reset(0);
  env->place_door(qs::DoorEnv::kRefX_m + 0.08, qs::DoorEnv::kRefY_m, -M_PI / 2);
  env->forward();
  const double nominal = GetParam() == "panda" ? 0.2626 : 0.2558;
  EXPECT_NEAR((site_pos(*env, "grip_site") - site_pos(*env, "handle")).norm(), nominal, 1e-3);
  for (uint64_t seed : {0, 1, 2}) {
    env->reset(seed);
    const double d = (site_pos(*env, "grip_site") - site_pos(*env, "handle")).norm();
    EXPECT_GT(d, 0.24) << GetParam() << " seed " << seed;
    EXPECT_LT(d, 0.27) << GetParam() << " seed " << seed;
    double total = 0.0;
    const std::vector<double> zero(env->spec().action_space.dim(), 0.0);
    qavatar_core::StepResult r;
    for (int t = 0; t < env->spec().horizon; ++t) {
      r = env->step(zero);
      total += r.reward;
      const double dist = r.info.metrics.at("handle_distance");
      EXPECT_NEAR(r.info.metrics.at("reach_reward"), 0.25 * (1 - std::tanh(10 * dist)), 1e-12);
    }
    const double handle = r.info.metrics.at("handle_qpos");
    std::printf("%s seed %d: rest distance %.4f m, motionless return %.3f, handle %.4f rad\n",
                GetParam().c_str(), static_cast<int>(seed), d, total, handle);
    EXPECT_GT(std::abs(handle), 0.01);
    EXPECT_LT(std::abs(handle), 0.0175);
    EXPECT_LT(total, 6.5);
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, DoorTest, ::testing::Values("panda", "ur5e"));

// ---------------------------------------------------------------------------------------------
// Scripted opening through the controller: resolved-rate control of the grip site's pose
// (position and orientation), turned into normalised joint-velocity actions a = qdot / 0.5.

namespace {

struct Pose {
  Vector3d p;
  Matrix3d r;  // columns: the hand's x, y, z axes in the world
};

Pose grip_pose(const qs::SimEnv& env) {
  const int s = env.arm().eef_site();
  Pose g;
  g.p = Eigen::Map<const Vector3d>(env.data()->site_xpos + 3 * s);
  g.r =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(env.data()->site_xmat + 9 * s);
  return g;
}

Matrix3d rotation_about(const Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Vector3d rotation_vector(const Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

// Resolved-rate gains (1/s). robosuite's soft default controller answers a velocity command over
// ~10 control steps (0.5 s), so the loop is kept slower than that to stay damped.
double kPositionGain = getenv("KP") ? atof(getenv("KP")) : 1.0, kRotationGain = getenv("KR") ? atof(getenv("KR")) : 0.8;

// One control step toward `target`; returns the pose error (m + rad).
double servo(qs::SimEnv& env, const Pose& target, double grip, std::vector<double>* action) {
  const mjModel* m = env.model();
  const size_t n = env.arm().dof();
  std::vector<double> jp(3 * m->nv), jr(3 * m->nv);
  mj_jacSite(m, env.data(), jp.data(), jr.data(), env.arm().eef_site());
  Eigen::MatrixXd j(6, n);
  for (size_t c = 0; c < n; ++c) {
    for (int r = 0; r < 3; ++r) {
      j(r, c) = jp[r * m->nv + env.arm().dof_address()[c]];
      j(3 + r, c) = jr[r * m->nv + env.arm().dof_address()[c]];
    }
  }
  const Pose now = grip_pose(env);
  Eigen::Matrix<double, 6, 1> twist;
  const Vector3d dp = target.p - now.p;
  const Vector3d dr = rotation_vector(target.r * now.r.transpose());
  twist.head<3>() = kPositionGain * dp;
  twist.tail<3>() = kRotationGain * dr;
  if (twist.head<3>().norm() > 0.12) twist.head<3>() *= 0.12 / twist.head<3>().norm();
  if (twist.tail<3>().norm() > 0.6) twist.tail<3>() *= 0.6 / twist.tail<3>().norm();
  const Eigen::MatrixXd jjt = j * j.transpose() + 1e-3 * Eigen::MatrixXd::Identity(6, 6);
  const Eigen::VectorXd dq = j.transpose() * jjt.ldlt().solve(twist);
  action->assign(env.spec().action_space.dim(), 0.0);
  for (size_t i = 0; i < n; ++i) (*action)[i] = std::clamp(dq[i] / 0.5, -1.0, 1.0);
  (*action)[n] = grip;
  return dp.norm() + dr.norm();
}

struct OpeningResult {
  double reach_error = 1e9;  // pose error at the grasp, m + rad
  double latch_min = 0.0;    // most negative handle angle reached, rad
  double hinge_max = 0.0;    // widest door opening, rad
  bool success = false;
};

// Grasp the bar at the handle site from above (fingers pinching its front and back faces),
// turn the handle to -1.35 rad with the hand following the bar, then swing the door open with
// the hand following the handle.
OpeningResult open_door(qs::DoorEnv& env, double grasp_x, double tilt) {
  OpeningResult out;
  const int latch_body = mj_name2id(env.model(), mjOBJ_BODY, "latch");
  auto latch_rotation = [&] {
    return Matrix3d(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
        env.data()->xmat + 9 * latch_body));
  };
  // Hand axes in the latch frame: z (approach) = -latch z (down), y (finger travel) = +-latch y,
  // the sign that is nearer the hand's orientation at the start (the fingers are symmetric).
  const double finger_sign = grip_pose(env).r.col(1).dot(latch_rotation().col(1)) >= 0 ? 1.0 : -1.0;
  const Vector3d grasp_local(grasp_x, -0.10, 0.0);  // on the lever's axis, latch frame
  auto grasp = [&] {
    const Matrix3d l = latch_rotation();
    Pose g;
    g.p = body_pos(env, "latch") + l * grasp_local;
    g.r.col(2) = -l.col(2);
    g.r.col(1) = finger_sign * l.col(1);
    g.r.col(0) = g.r.col(1).cross(g.r.col(2));
    g.r = rotation_about(l.col(1), -tilt) * g.r;  // wrist toward the bar's root side
    return g;
  };
  std::vector<double> a;
  auto step = [&](const Pose& target, double grip) {
    const double err = servo(env, target, grip, &a);
    const auto r = env.step(a);
    out.latch_min = std::min(out.latch_min, env.data()->qpos[env.latch_qpos_address()]);
    out.hinge_max = std::max(out.hinge_max, env.data()->qpos[env.hinge_qpos_address()]);
    out.success = out.success || r.info.success;
    return err;
  };
  // 1. Above the grasp (8 cm), gripper opening; 2. down onto the bar.
  Pose above = grasp();
  above.p[2] += 0.08;
  for (int t = 0; t < 300; ++t) {
    const double err = step(above, -1.0);
    if (getenv("DOOR_DEBUG") && t % 20 == 0) std::printf("above t %d err %.4f\n", t, err);
    if (err < 0.01) break;
  }
  for (int t = 0; t < 150; ++t) {
    out.reach_error = step(grasp(), -1.0);
    if (getenv("DOOR_DEBUG") && t % 20 == 0) std::printf("down t %d err %.4f\n", t, out.reach_error);
  }
  // 3. Close (8 control steps from fully open to fully closed), holding the pose.
  const Pose held = grasp();
  for (int t = 0; t < 12; ++t) step(held, 1.0);
  // 4. Turn: the target is the grasp rotated about the latch axis to a goal angle that ramps to
  // -1.35 rad at 0.6 rad/s (the soft arm follows a moving target with a lag; a goal set from
  // the measured angle would crawl).
  double turn_goal = 0.0;
  for (int t = 0; t < 160 && env.data()->qpos[env.latch_qpos_address()] > -1.3; ++t) {
    turn_goal = std::max(turn_goal - 0.03, -1.35);
    const double q = env.data()->qpos[env.latch_qpos_address()];
    const Vector3d anchor = joint_anchor(env, "latch");
    const Matrix3d turn = rotation_about(joint_axis(env, "latch"), turn_goal - q);
    Pose g = grasp();
    g.p = anchor + turn * (g.p - anchor);
    g.r = turn * g.r;
    step(g, 1.0);
    if (getenv("DOOR_DEBUG") && t % 10 == 0) std::printf("turn t %d latch %.3f\n", t, q);
  }
  // 5. Pull: the grasp swung about the hinge axis to a goal that ramps to 0.36 rad at 0.2 rad/s,
  // the handle held turned.
  double swing_goal = 0.0;
  for (int t = 0; t < 300 && !out.success; ++t) {
    swing_goal = std::min(swing_goal + 0.01, 0.36);
    const double q = env.data()->qpos[env.hinge_qpos_address()];
    const Vector3d anchor = joint_anchor(env, "door_hinge");
    const Matrix3d swing = rotation_about(joint_axis(env, "door_hinge"), swing_goal - q);
    const double l = env.data()->qpos[env.latch_qpos_address()];
    const Matrix3d hold_turn = rotation_about(joint_axis(env, "latch"), std::min(0.0, -1.35 - l));
    const Vector3d latch_anchor = joint_anchor(env, "latch");
    Pose g = grasp();
    g.p = latch_anchor + hold_turn * (g.p - latch_anchor);
    g.r = hold_turn * g.r;
    g.p = anchor + swing * (g.p - anchor);
    g.r = swing * g.r;
    step(g, 1.0);
    if (getenv("DOOR_DEBUG") && t % 10 == 0)
      std::printf("pull t %d hinge %.3f latch %.3f\n", t, q, l);
  }
  return out;
}

// Press the lever down with the closed gripper and drag the door open: robosuite's Robotiq holds
// its inner fingers only through two soft tendons (stiffness 0.4), so a pinch of the 3 cm lever
// slips before it can turn the 1 N m/rad spring; used as a closed pusher it carries the press.
// The latch opens turned 1.23 rad either way (robosuite_v131.md section 5): the turn is the
// sign that moves the lever's end down. The grip site is held `kAbove` over the handle site
// along the latch's z (the closed fingertips reach 1.8 cm past the grip site, the lever's top
// face is 2 cm over its axis), the hand pointing down the latch's z, the fingers along its y.
OpeningResult open_door(qs::DoorEnv& env) {
  constexpr double kAbove = 0.035;
  OpeningResult out;
  const int latch_body = mj_name2id(env.model(), mjOBJ_BODY, "latch");
  const int latch_q = env.latch_qpos_address(), hinge_q = env.hinge_qpos_address();
  auto latch_rotation = [&] {
    return Matrix3d(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
        env.data()->xmat + 9 * latch_body));
  };
  const double finger_sign = grip_pose(env).r.col(1).dot(latch_rotation().col(1)) >= 0 ? 1.0 : -1.0;
  const Vector3d handle_local(0.125, -0.10, 0.0);  // the handle site, latch frame
  auto contact_pose = [&](double lift) {
    const Matrix3d l = latch_rotation();
    Pose g;
    g.p = body_pos(env, "latch") + l * (handle_local + Vector3d(0, 0, kAbove + lift));
    g.r.col(2) = -l.col(2);
    g.r.col(1) = finger_sign * l.col(1);
    g.r.col(0) = g.r.col(1).cross(g.r.col(2));
    return g;
  };
  // Which turn lowers the lever's end: the handle site's motion for a small turn about the axis.
  const Vector3d axis = joint_axis(env, "latch"), anchor0 = joint_anchor(env, "latch");
  const Vector3d site0 = site_pos(env, "handle");
  const double down = (rotation_about(axis, 0.1) * (site0 - anchor0))[2] < (site0 - anchor0)[2] ? 1 : -1;
  std::vector<double> a;
  auto step = [&](const Pose& target) {
    const double err = servo(env, target, 1.0, &a);  // the gripper closed throughout
    const auto r = env.step(a);
    out.latch_min = std::min(out.latch_min, -std::abs(env.data()->qpos[latch_q]));
    out.hinge_max = std::max(out.hinge_max, env.data()->qpos[hinge_q]);
    out.success = out.success || r.info.success;
    return err;
  };
  auto debug = [&](const char* phase, int t, double err) {
    if (getenv("DOOR_DEBUG") && t % 10 == 0)
      std::printf("%s t %d err %.4f latch %.3f hinge %.3f\n", phase, t, err,
                  env.data()->qpos[latch_q], env.data()->qpos[hinge_q]);
  };
  // 1. 8 cm above the lever's end; 2. down onto its top face.
  for (int t = 0; t < 300; ++t) {
    const double err = step(contact_pose(0.08));
    debug("above", t, err);
    if (err < 0.01) break;
  }
  for (int t = 0; t < 100; ++t) debug("down", t, out.reach_error = step(contact_pose(0.0)));
  // 3. Press: the contact pose turned about the latch axis to a goal that ramps to 1.4 rad at
  // 0.6 rad/s, 5 mm into the face (the soft arm follows a moving goal with a lag).
  double turn_goal = 0.0;
  for (int t = 0; t < 200 && std::abs(env.data()->qpos[latch_q]) < 1.3; ++t) {
    turn_goal = std::min(turn_goal + 0.03, 1.4);
    const double q = down * env.data()->qpos[latch_q];
    const Vector3d anchor = joint_anchor(env, "latch");
    const Matrix3d turn = rotation_about(joint_axis(env, "latch"), down * (turn_goal - q));
    Pose g = contact_pose(-0.005);
    g.p = anchor + turn * (g.p - anchor);
    g.r = turn * g.r;
    debug("press", t, step(g));
  }
  // 4. Drag: the pressing pose swung about the hinge to a goal that ramps to 0.36 rad at
  // 0.2 rad/s, the handle held at 1.4 rad.
  double swing_goal = 0.0;
  for (int t = 0; t < 300 && !out.success; ++t) {
    swing_goal = std::min(swing_goal + 0.01, 0.36);
    const double q = env.data()->qpos[hinge_q];
    const Vector3d hinge_anchor = joint_anchor(env, "door_hinge");
    const Matrix3d swing = rotation_about(joint_axis(env, "door_hinge"), swing_goal - q);
    const double l = down * env.data()->qpos[latch_q];
    const Vector3d anchor = joint_anchor(env, "latch");
    const Matrix3d hold = rotation_about(joint_axis(env, "latch"), down * std::max(0.0, 1.4 - l));
    Pose g = contact_pose(-0.005);
    g.p = anchor + hold * (g.p - anchor);
    g.r = hold * g.r;
    g.p = hinge_anchor + swing * (g.p - hinge_anchor);
    g.r = swing * g.r;
    debug("drag", t, step(g));
  }
  return out;
}

// Pinch the lever at the handle site from above (the fingers on its front and back faces), turn
// it 1.35 rad the way that lowers its end, then swing the door open with the hand following the
// handle; each goal ramps (0.6 rad/s turn, 0.2 rad/s swing) for the soft arm to follow. Needs a
// firm pinch: the Panda's pads (20 N servos, friction 2) give one, the Robotiq's tendon-held
// fingers do not (open_door presses instead).
OpeningResult open_door_pinched(qs::DoorEnv& env) {
  OpeningResult out;
  const int latch_body = mj_name2id(env.model(), mjOBJ_BODY, "latch");
  const int latch_q = env.latch_qpos_address(), hinge_q = env.hinge_qpos_address();
  auto latch_rotation = [&] {
    return Matrix3d(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
        env.data()->xmat + 9 * latch_body));
  };
  const double finger_sign = grip_pose(env).r.col(1).dot(latch_rotation().col(1)) >= 0 ? 1.0 : -1.0;
  auto grasp = [&](double lift) {
    const Matrix3d l = latch_rotation();
    Pose g;
    g.p = body_pos(env, "latch") + l * Vector3d(0.125, -0.10, lift);
    g.r.col(2) = -l.col(2);
    g.r.col(1) = finger_sign * l.col(1);
    g.r.col(0) = g.r.col(1).cross(g.r.col(2));
    return g;
  };
  const Vector3d axis = joint_axis(env, "latch"), anchor0 = joint_anchor(env, "latch");
  const Vector3d site0 = site_pos(env, "handle");
  const double down = (rotation_about(axis, 0.1) * (site0 - anchor0))[2] < (site0 - anchor0)[2] ? 1 : -1;
  std::vector<double> a;
  auto step = [&](const Pose& target, double grip) {
    const double err = servo(env, target, grip, &a);
    const auto r = env.step(a);
    out.latch_min = std::min(out.latch_min, -std::abs(env.data()->qpos[latch_q]));
    out.hinge_max = std::max(out.hinge_max, env.data()->qpos[hinge_q]);
    out.success = out.success || r.info.success;
    return err;
  };
  auto debug = [&](const char* phase, int t, double err) {
    if (getenv("DOOR_DEBUG") && t % 10 == 0)
      std::printf("%s t %d err %.4f latch %.3f hinge %.3f\n", phase, t, err,
                  env.data()->qpos[latch_q], env.data()->qpos[hinge_q]);
  };
  for (int t = 0; t < 300; ++t) {
    const double err = step(grasp(0.08), -1.0);
    debug("above", t, err);
    if (err < 0.01) break;
  }
  for (int t = 0; t < 100; ++t) debug("down", t, out.reach_error = step(grasp(0.0), -1.0));
  for (int t = 0; t < 12; ++t) step(grasp(0.0), 1.0);
  double turn_goal = 0.0;
  for (int t = 0; t < 200 && std::abs(env.data()->qpos[latch_q]) < 1.3; ++t) {
    turn_goal = std::min(turn_goal + 0.03, 1.35);
    const double q = down * env.data()->qpos[latch_q];
    const Vector3d anchor = joint_anchor(env, "latch");
    const Matrix3d turn = rotation_about(joint_axis(env, "latch"), down * (turn_goal - q));
    Pose g = grasp(0.0);
    g.p = anchor + turn * (g.p - anchor);
    g.r = turn * g.r;
    debug("turn", t, step(g, 1.0));
  }
  double swing_goal = 0.0;
  for (int t = 0; t < 300 && !out.success; ++t) {
    swing_goal = std::min(swing_goal + 0.01, 0.36);
    const double q = env.data()->qpos[hinge_q];
    const Vector3d hinge_anchor = joint_anchor(env, "door_hinge");
    const Matrix3d swing = rotation_about(joint_axis(env, "door_hinge"), swing_goal - q);
    const double l = down * env.data()->qpos[latch_q];
    const Vector3d anchor = joint_anchor(env, "latch");
    const Matrix3d hold = rotation_about(joint_axis(env, "latch"), down * std::max(0.0, 1.35 - l));
    Pose g = grasp(0.0);
    g.p = anchor + hold * (g.p - anchor);
    g.r = hold * g.r;
    g.p = hinge_anchor + swing * (g.p - hinge_anchor);
    g.r = swing * g.r;
    debug("swing", t, step(g, 1.0));
  }
  return out;
}

}  // namespace

class DoorOpeningTest : public ::testing::TestWithParam<int> {};

// UR5e: grasp, turn and pull open at every extreme placement.
TEST_P(DoorOpeningTest, PandaPinchOpensTheDoorThroughTheController) {
  auto env = make_door("panda");
  env->reset(1);
  place(*env, kExtremes[GetParam()]);
  const OpeningResult r = open_door_pinched(*env);
  EXPECT_LT(r.reach_error, 0.05) << "grasp pose reached";
  EXPECT_LT(r.latch_min, -1.2) << "handle turned past the latch";
  EXPECT_GT(r.hinge_max, 0.3) << "door opened";
  EXPECT_TRUE(r.success);
}

TEST_P(DoorOpeningTest, Ur5eOpensTheDoorThroughTheController) {
  auto env = make_door("ur5e");
  env->reset(1);
  place(*env, kExtremes[GetParam()]);
  const OpeningResult r = open_door(*env);
  EXPECT_LT(r.reach_error, 0.05) << "grasp pose reached";
  EXPECT_LT(r.latch_min, -1.2) << "handle turned past the latch";
  EXPECT_GT(r.hinge_max, 0.3) << "door opened";
  EXPECT_TRUE(r.success);
}

namespace {

// Panda: open_door's grasp from above reaches the bar (0.1 mm) but cannot turn it: the bar is
// pinched along the latch axis, so lifting it rests on the fingers' friction, and the Panda's
// finger servos (kp 200 N/m) press a 4 cm bar with about 3.3 N each; the bar slips out of the grip
// at -0.6 to -1.1 rad of the -1.25 the bolt needs (README, "Reachability"). From below, the bar
// rests on the palm, which lifts it by contact; the door itself needs little force to swing.
OpeningResult open_door_from_below(qs::DoorEnv& env) {
  constexpr double kGraspX = 0.10;  // latch-local x of the grasp on the bar's axis
  constexpr double kTilt = 0.6;     // hand turned about the latch axis (joint range below the bar)
  constexpr double kBelow = 0.03;   // the approach starts this far below the grasp
  OpeningResult out;
  door_test::ArmIk ik(env);
  const int latch_body = mj_name2id(env.model(), mjOBJ_BODY, "latch");
  const int latch_q = env.latch_qpos_address(), hinge_q = env.hinge_qpos_address();
  // Hand z up (+latch z), fingers along the latch axis, turned by kTilt about it.
  auto grasp = [&](const mjData* d, double below) {
    const Matrix3d l =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * latch_body);
    door_test::GripPose g;
    g.r.col(0) = -l.col(0);
    g.r.col(1) = -l.col(1);
    g.r.col(2) = l.col(2);
    g.r = rotation_about(l.col(1), kTilt) * g.r;
    g.p = Eigen::Map<const Vector3d>(d->xpos + 3 * latch_body) + l * Vector3d(kGraspX, -0.10, 0.0) -
          below * g.r.col(2);
    return g;
  };
  // Joints for the grasp with the door state set by `pose_door` in the scratch copy.
  auto joints_for = [&](auto pose_door) {
    ik.load(env.data());
    pose_door(ik.scratch());
    ik.update();
    const door_test::GripPose t = grasp(ik.scratch(), 0.0);
    ik.load(env.data());
    ik.solve(t, 50);
    return ik.q();
  };
  std::vector<double> a(env.spec().action_space.dim(), 0.0);
  const size_t n = env.arm().dof();
  auto step = [&](const Eigen::VectorXd& goal, double grip, double gain) {
    ik.load(env.data());
    const Eigen::VectorXd e = goal - ik.q();
    for (size_t i = 0; i < n; ++i) a[i] = std::clamp(gain * e[i] / 0.5, -1.0, 1.0);
    a[n] = grip;
    const auto r = env.step(a);
    out.latch_min = std::min(out.latch_min, env.data()->qpos[latch_q]);
    out.hinge_max = std::max(out.hinge_max, env.data()->qpos[hinge_q]);
    out.success = out.success || r.info.success;
    return e.cwiseAbs().maxCoeff();
  };
  // From the scratch state's joints (at the approach start), the grasp followed kinematically
  // through the turn to -1.35 rad and the swing to 0.34 rad stays exact and free of contact: the
  // joints' branch that the approach starts on can carry the whole opening. The scratch joints are
  // restored afterwards.
  auto path_is_feasible = [&] {
    const Eigen::VectorXd q0 = ik.q();
    bool ok = true;
    for (int k = 0; k <= 27 + 17 && ok; ++k) {
      ik.scratch()->qpos[latch_q] = k <= 27 ? -0.05 * k : -1.35;
      ik.scratch()->qpos[hinge_q] = k <= 27 ? 0.0 : 0.02 * (k - 27);
      ik.update();
      const door_test::GripPose t = grasp(ik.scratch(), 0.0);
      ik.solve(t, 200);
      ok = ik.position_error(t) < 3e-3 && ik.rotation_error(t) < 0.03 && !ik.collides();
    }
    ik.scratch()->qpos[latch_q] = 0.0;
    ik.scratch()->qpos[hinge_q] = 0.0;
    ik.set_q(q0);
    return ok;
  };
  // 1. Plan the start of the approach (fingers open, no contact), from the current joints or a
  // deterministic restart, and move there in joint space.
  Eigen::VectorXd start;
  for (int k = 0; k < 30 && start.size() == 0; ++k) {
    ik.load(env.data());
    const auto& gs = env.robot().gripper;
    for (size_t i = 0; i < gs.joints.size(); ++i) {
      const int j = mj_name2id(env.model(), mjOBJ_JOINT, gs.joints[i].c_str());
      ik.scratch()->qpos[env.model()->jnt_qposadr[j]] = gs.open_qpos[i];
    }
    ik.set_q(ik.seed(k, ik.q()));
    const door_test::GripPose t = grasp(ik.scratch(), kBelow);
    ik.solve(t, 600);
    if (ik.position_error(t) < 2e-3 && ik.rotation_error(t) < 0.02 && !ik.collides() &&
        path_is_feasible())
      start = ik.q();
  }
  if (start.size() == 0) return out;
  for (int t = 0; t < 400 && step(start, -1.0, 4.0) > 0.01; ++t) {
  }
  // 2. Up onto the bar, gripper opening; 3. close on it.
  for (int t = 0; t < 60; ++t) {
    ik.load(env.data());
    const door_test::GripPose g = grasp(env.data(), std::max(0.0, kBelow * (1.0 - t / 40.0)));
    ik.solve(g, 50);
    step(ik.q(), -1.0, 5.0);
  }
  const door_test::GripPose at = grasp(env.data(), 0.0);
  const Pose now = grip_pose(env);
  out.reach_error = (at.p - now.p).norm() + rotation_vector(at.r * now.r.transpose()).norm();
  for (int t = 0; t < 12; ++t) step(joints_for([](mjData*) {}), 1.0, 5.0);
  // 4. Turn: the hand leads the handle by up to 0.3 rad (the grip gives a little), to -1.5 rad.
  double turn = 0.0;
  for (int t = 0; t < 160 && env.data()->qpos[latch_q] > -1.32; ++t) {
    turn = std::max({turn - 0.04, env.data()->qpos[latch_q] - 0.3, -1.5});
    step(joints_for([&](mjData* d) { d->qpos[latch_q] = turn; }), 1.0, 5.0);
  }
  // 5. Pull: the grasp swung about the hinge toward 0.35 rad, the handle held turned.
  for (int t = 0; t < 200 && env.data()->qpos[hinge_q] < 0.32; ++t) {
    const double goal = std::min(env.data()->qpos[hinge_q] + 0.05, 0.35);
    step(joints_for([&](mjData* d) {
           d->qpos[latch_q] = turn;
           d->qpos[hinge_q] = goal;
         }),
         1.0, 5.0);
  }
  return out;
}

}  // namespace

// Panda: grasp from below, turn and pull open at every extreme placement.
TEST_P(DoorOpeningTest, PandaOpensTheDoorThroughTheController) {
  auto env = make_door("panda");
  env->reset(1);
  place(*env, kExtremes[GetParam()]);
  const OpeningResult r = open_door_from_below(*env);
  EXPECT_LT(r.reach_error, 0.01) << "grasp pose reached";
  EXPECT_LT(r.latch_min, -1.25) << "handle turned past the latch";
  EXPECT_GT(r.hinge_max, 0.3) << "door opened";
  EXPECT_TRUE(r.success);
}

INSTANTIATE_TEST_SUITE_P(ExtremePlacements, DoorOpeningTest, ::testing::Range(0, 4));
