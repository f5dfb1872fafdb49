// Wipe rewards, success and termination, from states set up by hand (Door: test_door.cpp), as
// robosuite v1.3.1 computes them (robosuite_v131.md section 6).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "qavatar_sim/registry.hpp"
#include "qavatar_sim/tasks/wipe.hpp"

namespace qs = qavatar_sim;

namespace {

template <typename T>
std::unique_ptr<T> make(const std::string& task, const std::string& robot) {
  auto env = qs::make_env(task, robot, {}, QAVATAR_SIM_SOURCE_MODELS);
  auto* typed = dynamic_cast<T*>(env.get());
  EXPECT_NE(typed, nullptr);
  env.release();
  return std::unique_ptr<T>(typed);
}

}  // namespace

class WipeTest : public ::testing::TestWithParam<std::string> {
 protected:
  // Raises the table so its top is 1 mm above the tool face's lowest corner sphere: the tool is
  // pressed on the table in the arm's rest pose.
  static void press_table_to_pad(qs::WipeEnv& env, double depth = 0.001) {
    const mjModel* m = env.model();
    double lowest = 1e9;
    for (int c = 1; c <= 4; ++c) {
      const int g = mj_name2id(m, mjOBJ_GEOM, ("wipe_corner" + std::to_string(c)).c_str());
      lowest = std::min(lowest, env.data()->geom_xpos[3 * g + 2]);
    }
    const int table = mj_name2id(m, mjOBJ_BODY, "wipe_table");
    env.model()->body_pos[3 * table + 2] = lowest + depth;  // table body origin = top surface
    env.forward();
  }
  // A point `height` above the face (along its normal, toward the hand) and `along` m along
  // the tool's long axis from the face centre.
  static std::array<double, 3> above_face(const qs::WipeEnv& env, double height, double along = 0) {
    double face[3], n[3];
    env.pad_face(face, n);
    const mjModel* m = env.model();
    const double* c1 = env.data()->geom_xpos + 3 * mj_name2id(m, mjOBJ_GEOM, "wipe_corner1");
    const double* c2 = env.data()->geom_xpos + 3 * mj_name2id(m, mjOBJ_GEOM, "wipe_corner2");
    double u[3] = {c1[0] - c2[0], c1[1] - c2[1], c1[2] - c2[2]};
    const double len = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    std::array<double, 3> p;
    for (int k = 0; k < 3; ++k) p[k] = face[k] + height * n[k] + along * u[k] / len;
    return p;
  }
  // Resets, presses the table against the pad and puts all 100 markers just above its face.
  static void put_every_marker_under_the_pressed_pad(qs::WipeEnv& env) {
    env.reset(11);
    press_table_to_pad(env);
    for (int i = 0; i < qs::WipeEnv::kMarkers; ++i) env.set_marker(i, above_face(env, 0.002));
    env.forward();
  }
};

TEST_P(WipeTest, MarkerUnderThePressedPadIsWipedExactlyOnce) {
  auto env = make<qs::WipeEnv>("wipe", GetParam());
  env->reset(11);
  press_table_to_pad(*env);
  ASSERT_TRUE(env->tool_in_contact());
  double face[3], n[3];
  env->pad_face(face, n);
  // Marker 0 right under the face centre (1 mm above the face); marker 1 beyond the corners.
  env->set_marker(0, above_face(*env, 0.001));
  env->set_marker(1, above_face(*env, 0.001, 0.07));
  env->forward();
  const auto first = env->evaluate();
  EXPECT_FALSE(first.terminated) << "arm contact " << first.metrics.at("arm_contact");
  EXPECT_EQ(first.metrics.at("new_wiped"), 1.0);
  EXPECT_TRUE(env->wiped(0));
  EXPECT_FALSE(env->wiped(1));
  const auto second = env->evaluate();
  EXPECT_EQ(second.metrics.at("new_wiped"), 0.0);
  EXPECT_EQ(env->wiped_count(), 1);
  // Same state otherwise, so the difference is the +50 (before scaling).
  EXPECT_NEAR(first.metrics.at("reward_unscaled") - second.metrics.at("reward_unscaled"), 50.0,
              1e-9);
  EXPECT_NEAR(first.reward - second.reward, 50.0 * env->reward_factor(), 1e-9);
  EXPECT_NEAR(env->reward_factor(), 1000.0 / (5000.0 + 1000.0 * 25.51), 1e-15);
  EXPECT_DOUBLE_EQ(env->observation()[0], 0.01);  // proportion_wiped
}

// robosuite's `contact` observation is a force test (|f - bias| > 1 N), not a geometric one:
// a light touch is a contact but not a `contact`; a press is both.
TEST_P(WipeTest, ContactFlagIsAForceTestLightTouchVsPress) {
  auto env = make<qs::WipeEnv>("wipe", GetParam());
  env->reset(11);
  EXPECT_EQ(env->observation().back(), 0.0);  // bias 0 at the reset; the tool weighs 0.3 N
  const std::vector<double> zero(env->spec().action_space.dim(), 0.0);
  env->step(zero);  // the bias is taken after this step, the pad in the air
  EXPECT_EQ(env->observation().back(), 0.0);
  const int table = mj_name2id(env->model(), mjOBJ_BODY, "wipe_table");
  press_table_to_pad(*env);  // top 1 mm into the pad's lowest corner
  const double touch_z = env->model()->body_pos[3 * table + 2];
  auto flag_at = [&](double depth_m) {
    env->model()->body_pos[3 * table + 2] = touch_z - 0.001 + depth_m;
    env->forward();
    return std::make_pair(env->tool_in_contact(), env->observation().back());
  };
  const auto light = flag_at(0.00002);  // 0.02 mm
  EXPECT_TRUE(light.first);
  EXPECT_EQ(light.second, 0.0) << "a light touch is below 1 N";
  const auto press = flag_at(0.004);  // 4 mm
  EXPECT_TRUE(press.first);
  EXPECT_EQ(press.second, 1.0) << "a press is above 1 N";
}

TEST_P(WipeTest, NoContactNoWipe) {
  auto env = make<qs::WipeEnv>("wipe", GetParam());
  env->reset(11);
  ASSERT_FALSE(env->tool_in_contact());
  env->set_marker(0, above_face(*env, 0.001));
  env->forward();
  EXPECT_EQ(env->data()->ncon, 0) << "nothing touches at rest";
  EXPECT_EQ(env->evaluate().metrics.at("new_wiped"), 0.0);
  EXPECT_EQ(env->observation().back(), 0.0);
}

TEST_P(WipeTest, JointNearALimitPenalisesAndTerminates) {
  auto env = make<qs::WipeEnv>("wipe", GetParam());
  env->reset(11);
  EXPECT_FALSE(env->evaluate().terminated);
  const int j = env->arm().joint_ids()[0];
  env->data()->qpos[env->arm().qpos_address()[0]] = env->model()->jnt_range[2 * j + 1] - 0.05;
  env->forward();
  const auto e = env->evaluate();
  EXPECT_TRUE(e.terminated);
  EXPECT_FALSE(e.success);
  EXPECT_DOUBLE_EQ(e.metrics.at("reward_unscaled"), -10.0);
  EXPECT_DOUBLE_EQ(e.reward, -10.0 * env->reward_factor());
}

TEST_P(WipeTest, ArmCollisionPenalisesAndTerminates) {
  auto env = make<qs::WipeEnv>("wipe", GetParam());
  env->reset(11);
  // Put the table where the arm's wrist is.
  const int table = mj_name2id(env->model(), mjOBJ_BODY, "wipe_table");
  const int link = env->arm().arm_bodies()[1];  // the body above the hand/flange
  for (int k = 0; k < 3; ++k)
    env->model()->body_pos[3 * table + k] = env->data()->xpos[3 * link + k] + (k == 2 ? 0.02 : 0.0);
  env->forward();
  auto e = env->evaluate();
  EXPECT_EQ(e.metrics.at("arm_contact"), 1.0);
  EXPECT_TRUE(e.terminated);
  EXPECT_DOUBLE_EQ(e.metrics.at("reward_unscaled"), -10.0);
  // Through step() too.
  const auto r = env->step(std::vector<double>(env->spec().action_space.dim(), 0.0));
  EXPECT_TRUE(r.terminated);
  EXPECT_LT(r.reward, 0.0);
}

TEST_P(WipeTest, AllMarkersWipedIsSuccessAndTerminates) {
  auto env = make<qs::WipeEnv>("wipe", GetParam());
  put_every_marker_under_the_pressed_pad(*env);
  const auto e = env->evaluate();
  EXPECT_EQ(e.metrics.at("new_wiped"), 100.0);
  EXPECT_TRUE(e.success);
  EXPECT_TRUE(e.terminated);
  // No markers remain, so no distance term: 100 x 50 + 25.5 + the contact-force terms.
  EXPECT_NEAR(e.metrics.at("reward_unscaled"), 100 * 50.0 + 25.5 + e.metrics.at("force_reward"),
              1e-9);
  EXPECT_DOUBLE_EQ(env->observation()[0], 1.0);
}

// robosuite: wipe_centroid is 0 once no marker remains, and gripper_to_wipe_centroid is
// centroid - eef_pos, so -eef_pos.
TEST_P(WipeTest, CentroidOffsetIsMinusTheEefOnceEveryMarkerIsWiped) {
  auto env = make<qs::WipeEnv>("wipe", GetParam());
  put_every_marker_under_the_pressed_pad(*env);
  env->evaluate();
  const auto obs = env->observation();
  const double* eef = env->data()->site_xpos + 3 * env->arm().eef_site();
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(obs[2 + k], 0.0) << "wipe_centroid[" << k << "]";
    EXPECT_EQ(obs[5 + k], -eef[k]) << "gripper_to_wipe_centroid[" << k << "]";
  }
}

TEST_P(WipeTest, ToolFrictionLeavesTheTableFrictionInForce) {
  // MuJoCo takes the larger of two geoms' frictions: the tool's must not exceed the table's.
  auto env = make<qs::WipeEnv>("wipe", GetParam());
  const mjModel* m = env->model();
  const int tool = mj_name2id(m, mjOBJ_BODY, "wipe_tool");
  int geoms = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != tool || m->geom_contype[g] == 0) continue;
    ++geoms;
    EXPECT_LE(m->geom_friction[3 * g], 0.03);
    EXPECT_DOUBLE_EQ(m->geom_solmix[g], 10000.0);
  }
  EXPECT_EQ(geoms, 14 + 7 + 14);
}

// The wipe test: a marker centre strictly between 0 and 0.02 m above the face plane and inside
// the corner rectangle (0.12 x 0.05) is wiped; one 2.5 cm above, one below the face and one
// 6.5 cm along the long axis are not.
TEST_P(WipeTest, WipeTestIsTheTwoCentimetreBandOverTheCornerRectangle) {
  auto env = make<qs::WipeEnv>("wipe", GetParam());
  env->reset(11);
  press_table_to_pad(*env);
  ASSERT_GT(env->data()->ncon, 0);
  env->set_marker(0, above_face(*env, 0.015));
  env->set_marker(1, above_face(*env, 0.025));
  env->set_marker(2, above_face(*env, -0.002));
  env->set_marker(3, above_face(*env, 0.005, 0.055));
  env->set_marker(4, above_face(*env, 0.005, 0.065));
  for (int i = 5; i < qs::WipeEnv::kMarkers; ++i) env->set_marker(i, {0.35, 0.3, 0.9});
  env->forward();
  const auto e = env->evaluate();
  EXPECT_EQ(e.metrics.at("new_wiped"), 2.0);
  EXPECT_TRUE(env->wiped(0));
  EXPECT_FALSE(env->wiped(1));
  EXPECT_FALSE(env->wiped(2));
  EXPECT_TRUE(env->wiped(3));
  EXPECT_FALSE(env->wiped(4));
}

// The force terms read the raw |F| at the START of the control step (robosuite pushes it on
// the first substep); the +0.01 term and the contact observation read |F - bias| at the end,
// with the bias 0 until the first step is over and that step's reading after it.
TEST_P(WipeTest, ForceTermsReadTheStartOfTheStepContactReadsTheEnd) {
  auto env = make<qs::WipeEnv>("wipe", GetParam());
  env->reset(11);
  const std::vector<double> zero(env->spec().action_space.dim(), 0.0);
  const int sensor = env->model()->sensor_adr[mj_name2id(env->model(), mjOBJ_SENSOR, "tool_force")];
  auto force_now = [&] {
    const double* f = env->data()->sensordata + sensor;
    return std::array<double, 3>{f[0], f[1], f[2]};
  };
  auto norm = [](const std::array<double, 3>& f) {
    return std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  };
  const auto r1 = env->step(zero);
  const auto bias = force_now();  // the first step's end-of-step reading
  EXPECT_EQ(r1.observation.back(), norm(bias) > 1.0 ? 1.0 : 0.0) << "bias 0 during step 1";
  press_table_to_pad(*env, 0.004);  // the next step starts pressed
  env->forward();
  const double start = norm(force_now());
  EXPECT_GT(start, 1.0);
  const auto r2 = env->step(zero);
  EXPECT_DOUBLE_EQ(r2.info.metrics.at("force_n"), start);
  EXPECT_DOUBLE_EQ(env->step_start_force(), start);
  const auto end = force_now();
  const std::array<double, 3> d = {end[0] - bias[0], end[1] - bias[1], end[2] - bias[2]};
  EXPECT_EQ(r2.observation.back(), norm(d) > 1.0 ? 1.0 : 0.0);
  EXPECT_GT(r2.info.metrics.at("contacts"), 0.0) << "whole-scene contact count";
}

INSTANTIATE_TEST_SUITE_P(Robots, WipeTest, ::testing::Values("panda", "ur5e"));

// The whole path: the joint-velocity controller lowers the pad onto the table (resolved-rate
// motion from the site Jacobian) until it presses on a marker placed on the table under it.
TEST_P(WipeTest, PressingThePadThroughTheControllerWipesTheMarkerUnderIt) {
  auto env = make<qs::WipeEnv>("wipe", GetParam());
  env->reset(11);
  const mjModel* m = env->model();
  const double* pad = env->data()->site_xpos + 3 * env->arm().eef_site();
  // Marker 0 on the table right under the pad centre; the rest far away in a corner.
  env->set_marker(0, {pad[0], pad[1], qs::WipeEnv::kTableTop_m});
  for (int i = 1; i < qs::WipeEnv::kMarkers; ++i)
    env->set_marker(i, {0.35, 0.3, env->marker(0)[2]});
  env->forward();
  const size_t n = env->arm().dof();
  std::vector<double> jac(3 * m->nv), jacr(3 * m->nv);
  int wiped_steps = 0;
  double wiped_total = 0;
  bool pressed = false;
  // Hold the tool face level (its normal straight up) while lowering it: robosuite's soft tool
  // contacts need the face pressed a few mm into the table, and an orientation left free tilts.
  for (int t = 0; t < 200 && !pressed; ++t) {
    mj_jacSite(m, env->data(), jac.data(), jacr.data(), env->arm().eef_site());
    Eigen::MatrixXd j(6, n);
    for (size_t c = 0; c < n; ++c) {
      for (int r = 0; r < 3; ++r) {
        j(r, c) = jac[r * m->nv + env->arm().dof_address()[c]];
        j(3 + r, c) = jacr[r * m->nv + env->arm().dof_address()[c]];
      }
    }
    double face[3], normal[3];
    env->pad_face(face, normal);
    // 6 cm/s down (the face starts ~18-20 cm above the table), holding x, y over the marker, and
    // turning the face normal toward +z.
    Eigen::Matrix<double, 6, 1> twist;
    twist << 2.0 * (env->marker(0)[0] - pad[0]), 2.0 * (env->marker(0)[1] - pad[1]), -0.06, 0, 0, 0;
    twist.tail<3>() =
        2.0 * Eigen::Vector3d(normal[0], normal[1], normal[2]).cross(Eigen::Vector3d::UnitZ());
    const Eigen::VectorXd dq =
        j.transpose() *
        (j * j.transpose() + 1e-4 * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(twist);
    std::vector<double> a(n);
    for (size_t i = 0; i < n; ++i) a[i] = std::clamp(dq[i] / 0.5, -1.0, 1.0);
    const auto r = env->step(a);
    ASSERT_FALSE(r.terminated) << "step " << t << ": arm contact "
                               << r.info.metrics.at("arm_contact") << " joint limit "
                               << r.info.metrics.at("joint_limit");
    wiped_total += r.info.metrics.at("new_wiped");
    if (r.info.metrics.at("new_wiped") > 0) {
      ++wiped_steps;
      // Observed before the reward, as robosuite's observables: the wipe shows next step.
      EXPECT_EQ(r.observation[0], 0.0) << "proportion_wiped in the step that wiped";
    }
    pressed = env->wiped(0);
  }
  double face[3], normal[3];
  env->pad_face(face, normal);
  EXPECT_TRUE(pressed) << "the pad reached the table and wiped the marker; pad face at z "
                       << face[2] << ", marker at " << env->marker(0)[0] - face[0] << ", "
                       << env->marker(0)[1] - face[1] << " from it, normal z " << normal[2];
  EXPECT_TRUE(env->tool_in_contact());
  EXPECT_EQ(wiped_total, 1.0);
  EXPECT_EQ(wiped_steps, 1);
  EXPECT_FALSE(env->wiped(1));
  // Keep pressing: the marker is not counted again, and the observation now shows it.
  for (int t = 0; t < 5; ++t) {
    const auto r = env->step(std::vector<double>(n, 0.0));
    EXPECT_EQ(r.info.metrics.at("new_wiped"), 0.0);
    EXPECT_DOUBLE_EQ(r.observation[0], 0.01);
  }
}
