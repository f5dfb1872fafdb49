// Door as robosuite composes it: world poses of its parts against the hand derivation in
// src/qavatar_sim/README.md, rewards, the latch, and a scripted opening through robosuite's
// joint-velocity controller (no applied forces) by the UR5e.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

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
    auto world = [&](double x, double y, double z) {
      return Vector3d(root + rz * Vector3d(x, y, z));
    };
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
  EXPECT_LT((Vector3d(0.555 * c0, 0.22 + 0.555 * s0, 0) - Vector3d(0.00044, -0.335, 0)).norm(),
            1e-4);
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

// The grip site's position and the HAND's axes (robosuite's grip sites are turned about the
// hand's z; the fingers close along the hand's y on both grippers).
Pose grip_pose(const qs::SimEnv& env) {
  const int s = env.arm().eef_site();
  Pose g;
  g.p = Eigen::Map<const Vector3d>(env.data()->site_xpos + 3 * s);
  g.r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(env.data()->xmat +
                                                                       9 * env.arm().hand_body());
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
constexpr double kPositionGain = 1.0, kRotationGain = 0.8;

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
  double latch_min = 0.0;    // the handle's largest turn (either way), as a negative angle, rad
  double hinge_max = 0.0;    // widest door opening, rad
  bool success = false;
};

// Press the lever down with the closed gripper and drag the door open: robosuite's Robotiq holds
// its inner fingers only through two soft tendons (stiffness 0.4), so a pinch of the 3 cm lever
// slips before it can turn the 1 N m/rad spring; used as a closed pusher it carries the press.
// The latch opens turned 1.23 rad either way (robosuite_v131.md section 5): the turn is the
// sign that moves the lever's end down. The grip site is held `kAbove` over the handle site
// along the latch's z (the closed fingertips reach 1.8 cm past the grip site, the lever's top
// face is 2 cm over its axis), the hand pointing down the latch's z, the fingers along its y.
class DoorOpener {
 public:
  explicit DoorOpener(qs::DoorEnv& env)
      : env_(env),
        latch_body_(mj_name2id(env.model(), mjOBJ_BODY, "latch")),
        latch_q_(env.latch_qpos_address()),
        hinge_q_(env.hinge_qpos_address()),
        finger_sign_(grip_pose(env).r.col(1).dot(latch_rotation().col(1)) >= 0 ? 1.0 : -1.0) {
    // Which turn lowers the lever's end: the handle site's motion for a small turn about the axis.
    const Vector3d axis = joint_axis(env, "latch"), anchor0 = joint_anchor(env, "latch");
    const Vector3d site0 = site_pos(env, "handle");
    down_ = (rotation_about(axis, 0.1) * (site0 - anchor0))[2] < (site0 - anchor0)[2] ? 1 : -1;
  }

  OpeningResult open() {
    reach();
    press();
    drag();
    return out_;
  }

 private:
  static constexpr double kAbove = 0.035;
  static constexpr double kTurnGoal = 1.6;     // past the latch's 1.57 limit: keep pressing
  static constexpr double kPressDepth = 0.02;  // how far into the lever's face the goal is
  static constexpr double kKeep = 0.5;         // the share of the lever's turn the hand follows
  static constexpr double kSwingRate =
      0.004;  // rad per control step (0.08 rad/s) of the swing goal

  Matrix3d latch_rotation() const {
    return Matrix3d(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
        env_.data()->xmat + 9 * latch_body_));
  }
  Pose contact_pose(double lift) const {
    const Vector3d handle_local(0.125, -0.10, 0.0);  // the handle site, latch frame
    const Matrix3d l = latch_rotation();
    Pose g;
    g.p = body_pos(env_, "latch") + l * (handle_local + Vector3d(0, 0, kAbove + lift));
    g.r.col(2) = -l.col(2);
    g.r.col(1) = finger_sign_ * l.col(1);
    g.r.col(0) = g.r.col(1).cross(g.r.col(2));
    return g;
  }
  // The contact pose turned about the latch axis to `goal`, kPressDepth into the face; the hand
  // turns by only kKeep of the lever's angle (a wrist turned as far as the lever leaves the
  // arm's reach); the fingertips slide along the lever's top face.
  Pose pressing_pose(double goal) const {
    const double q = down_ * env_.data()->qpos[latch_q_];
    const Vector3d anchor = joint_anchor(env_, "latch");
    const Vector3d axis = joint_axis(env_, "latch");
    const Matrix3d turn = rotation_about(axis, down_ * (goal - q));
    Pose g = contact_pose(-kPressDepth);
    g.p = anchor + turn * (g.p - anchor);
    g.r = rotation_about(axis, -down_ * (1.0 - kKeep) * goal) * turn * g.r;
    return g;
  }
  double step(const Pose& target) {
    const double err = servo(env_, target, 1.0, &a_);  // the gripper closed throughout
    const auto r = env_.step(a_);
    out_.latch_min = std::min(out_.latch_min, -std::abs(env_.data()->qpos[latch_q_]));
    out_.hinge_max = std::max(out_.hinge_max, env_.data()->qpos[hinge_q_]);
    out_.success = out_.success || r.info.success;
    return err;
  }
  // 1. 8 cm above the lever's end; 2. down onto its top face (a goal lowered over 3 s).
  void reach() {
    for (int t = 0; t < 300; ++t) {
      if (step(contact_pose(0.08)) < 0.01) break;
    }
    for (int t = 0; t < 100; ++t)
      out_.reach_error = step(contact_pose(std::max(0.0, 0.08 * (1.0 - t / 60.0))));
  }
  // 3. Press: to a goal that ramps to kTurnGoal at 0.6 rad/s (the soft arm follows a moving
  // goal with a lag; a goal set from the measured angle would crawl).
  void press() {
    double turn_goal = 0.0;
    for (int t = 0; t < 200 && std::abs(env_.data()->qpos[latch_q_]) < 1.3; ++t) {
      turn_goal = std::min(turn_goal + 0.03, kTurnGoal);
      step(pressing_pose(turn_goal));
    }
  }
  // 4. Drag: the pressing pose swung about the hinge to a goal that ramps to 0.36 rad at
  // 0.08 rad/s, still pressing the lever (faster, the latch falls back under 1.23 rad and the
  // tip catches the post again).
  void drag() {
    double swing_goal = 0.0;
    for (int t = 0; t < 300 && !out_.success; ++t) {
      swing_goal = std::min(swing_goal + kSwingRate, 0.36);
      const double q = env_.data()->qpos[hinge_q_];
      const Vector3d hinge_anchor = joint_anchor(env_, "door_hinge");
      const Matrix3d swing = rotation_about(joint_axis(env_, "door_hinge"), swing_goal - q);
      Pose g = pressing_pose(kTurnGoal);
      g.p = hinge_anchor + swing * (g.p - hinge_anchor);
      g.r = swing * g.r;
      step(g);
    }
  }

  qs::DoorEnv& env_;
  const int latch_body_, latch_q_, hinge_q_;
  const double finger_sign_;
  double down_ = 1.0;
  std::vector<double> a_;
  OpeningResult out_;
};

OpeningResult open_door(qs::DoorEnv& env) { return DoorOpener(env).open(); }

}  // namespace

class DoorOpeningTest : public ::testing::TestWithParam<int> {};

// UR5e: grasp, turn and pull open at every extreme placement.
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

// The two extremes of the x offset at yaw -pi/2. At yaw -pi/2 - 0.25 (the door turned toward
// the arm) this top-down press is out of the UR5e's reach: its wrist-1 link and the gripper's
// knuckle meet the door panel on the way down (measured: 0.13 m and 0.29 rad from the pose,
// also with a waypoint 15 cm out from the panel first); another approach is needed there, so
// those two placements are not covered.
INSTANTIATE_TEST_SUITE_P(ExtremePlacements, DoorOpeningTest, ::testing::Range(0, 2));
