// The four task/robot pairs: sizes and element names, the registry's errors, action handling,
// the joint-velocity controller, and determinism under a seed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <set>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_sim/registry.hpp"
#include "qavatar_sim/tasks/door.hpp"
#include "qavatar_sim/tasks/wipe.hpp"

namespace qs = qavatar_sim;

namespace {

std::unique_ptr<qs::SimEnv> make(const std::string& task, const std::string& robot,
                                 qs::TaskConfig c = {}) {
  return qs::make_env(task, robot, c, QAVATAR_SIM_SOURCE_MODELS);
}

std::string config_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const qavatar_msgs::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Envs, SizesMatchThePaper) {
  const std::map<std::pair<std::string, std::string>, std::pair<size_t, size_t>> expected = {
      {{"door", "panda"}, {46, 8}},
      {{"door", "ur5e"}, {51, 7}},
      {{"wipe", "panda"}, {37, 7}},
      {{"wipe", "ur5e"}, {34, 6}}};
  ASSERT_EQ(qs::env_table().size(), 4u);
  for (const auto& e : qs::env_table()) {
    auto env = make(e.task, e.robot);
    const auto& s = env->spec();
    const auto want = expected.at({e.task, e.robot});
    EXPECT_EQ(s.observation_space.dim(), want.first) << e.task << "/" << e.robot;
    EXPECT_EQ(s.action_space.dim(), want.second) << e.task << "/" << e.robot;
    EXPECT_EQ(e.observation_dim, want.first);
    EXPECT_EQ(e.action_dim, want.second);
    EXPECT_EQ(s.observation_space.low.size(), want.first);
    EXPECT_EQ(s.observation_space.high.size(), want.first);
    EXPECT_EQ(s.horizon, 1000);
    EXPECT_DOUBLE_EQ(s.control_period_s, 0.05);
    EXPECT_DOUBLE_EQ(env->model()->opt.timestep, 0.002);
    const std::set<std::string> unique(s.observation_space.names.begin(),
                                       s.observation_space.names.end());
    EXPECT_EQ(unique.size(), want.first) << "observation names must be unique";
    EXPECT_EQ(env->reset(0).size(), want.first);
  }
}

TEST(Envs, ElementNamesFollowTheReferenceLayout) {
  auto door = make("door", "ur5e");
  const auto& n = door->spec().observation_space.names;
  const std::vector<std::string> head = {
      "door_pos_x",        "door_pos_y",          "door_pos_z",          "handle_pos_x",
      "handle_pos_y",      "handle_pos_z",        "door_to_eef_pos_x",   "door_to_eef_pos_y",
      "door_to_eef_pos_z", "handle_to_eef_pos_x", "handle_to_eef_pos_y", "handle_to_eef_pos_z",
      "hinge_qpos",        "handle_qpos",         "joint_pos_cos_0"};
  for (size_t i = 0; i < head.size(); ++i) EXPECT_EQ(n[i], head[i]) << i;
  EXPECT_EQ(n[14 + 6], "joint_pos_sin_0");
  EXPECT_EQ(n[14 + 12], "joint_vel_0");
  EXPECT_EQ(n[14 + 18], "eef_pos_x");
  EXPECT_EQ(n[14 + 21], "eef_quat_x");
  EXPECT_EQ(n[14 + 24], "eef_quat_w");
  EXPECT_EQ(n[14 + 25], "gripper_qpos_0");
  EXPECT_EQ(n[14 + 31], "gripper_qvel_0");
  EXPECT_EQ(n.back(), "gripper_qvel_5");
  EXPECT_EQ(door->spec().action_space.names.back(), "gripper");

  auto wipe = make("wipe", "panda");
  const auto& w = wipe->spec().observation_space.names;
  const std::vector<std::string> whead = {"proportion_wiped",
                                          "wipe_radius",
                                          "wipe_centroid_x",
                                          "wipe_centroid_y",
                                          "wipe_centroid_z",
                                          "gripper_to_wipe_centroid_x",
                                          "gripper_to_wipe_centroid_y",
                                          "gripper_to_wipe_centroid_z"};
  for (size_t i = 0; i < whead.size(); ++i) EXPECT_EQ(w[i], whead[i]) << i;
  EXPECT_EQ(w[8], "joint_pos_cos_0");
  EXPECT_EQ(w[8 + 28], "contact");
  EXPECT_EQ(w.size(), 37u);
  EXPECT_EQ(wipe->spec().action_space.names.back(), "joint_vel_6");
}

TEST(Envs, ObservationValuesAreConsistent) {
  auto env = make("door", "panda");
  const auto obs = env->reset(3);
  const mjData* d = env->data();
  const auto& qa = env->arm().qpos_address();
  for (size_t i = 0; i < 7; ++i) {
    EXPECT_DOUBLE_EQ(obs[14 + i], std::cos(d->qpos[qa[i]]));
    EXPECT_DOUBLE_EQ(obs[14 + 7 + i], std::sin(d->qpos[qa[i]]));
  }
  // eef quat (x, y, z, w) is the hand body orientation, unit length.
  const double* q = d->xquat + 4 * env->arm().hand_body();
  EXPECT_DOUBLE_EQ(obs[14 + 24], q[1]);
  EXPECT_DOUBLE_EQ(obs[14 + 27], q[0]);
  // handle_to_eef = handle - eef.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(obs[9 + k], obs[3 + k] - obs[14 + 21 + k], 1e-12);
  // Rest pose plus 0.02 rad noise.
  for (size_t i = 0; i < 7; ++i) EXPECT_NEAR(d->qpos[qa[i]], env->robot().rest_pose[i], 0.1);
}

TEST(Registry, UnknownNamesAndBadConfigAreConfigErrors) {
  std::string e = config_error([] { make("dance", "ur5e"); });
  EXPECT_NE(e.find("'dance'"), std::string::npos) << e;
  EXPECT_NE(e.find("door, wipe"), std::string::npos) << e;
  e = config_error([] { make("door", "kuka"); });
  EXPECT_NE(e.find("'kuka'"), std::string::npos) << e;
  EXPECT_NE(e.find("panda, ur5e"), std::string::npos) << e;
  qs::TaskConfig bad;
  bad.horizon = 0;
  e = config_error([&] { make("door", "ur5e", bad); });
  EXPECT_NE(e.find("horizon"), std::string::npos) << e;
  bad = {};
  bad.initial_noise_rad = 3.0;
  e = config_error([&] { make("wipe", "ur5e", bad); });
  EXPECT_NE(e.find("initial_noise"), std::string::npos) << e;
  qs::TaskConfig short_episodes;
  short_episodes.horizon = 50;
  EXPECT_EQ(make("wipe", "ur5e", short_episodes)->spec().horizon, 50);
}

// The task parameters are declared once: a params section reads into a TaskConfig, and keys,
// types and ranges are checked by the parameter system (naming the key).
TEST(Registry, TaskParametersAreDeclaredOnce) {
  qavatar_msgs::Parameters p("node");
  qs::declare_task_parameters(p, "env.");
  p.set_override("env.horizon:=50");
  p.set_override("env.reward_shaping:=false");
  const qs::TaskConfig c = qs::task_config_from_parameters(p, "env.");
  EXPECT_EQ(c.horizon, 50);
  EXPECT_FALSE(c.reward_shaping);
  EXPECT_DOUBLE_EQ(c.initial_noise_rad, 0.02);
  std::string e = config_error([&] { p.set_override("env.horizon:=0"); });
  EXPECT_NE(e.find("env.horizon"), std::string::npos) << e;
  e = config_error([&] { p.set_override("env.horizn:=10"); });
  EXPECT_NE(e.find("env.horizn"), std::string::npos) << e;
  e = config_error([&] { p.set_override("env.initial_noise:=3.0"); });
  EXPECT_NE(e.find("env.initial_noise"), std::string::npos) << e;
}

TEST(Envs, BadActionsAreRejectedNeverThrown) {
  auto env = make("door", "ur5e");
  env->reset(1);
  qavatar_core::StepResult r;
  EXPECT_NO_THROW(r = env->step({0.1, 0.2}));
  EXPECT_EQ(r.info.metrics.at("action_rejected"), 1.0);
  std::vector<double> nan_action(7, 0.0);
  nan_action[2] = std::nan("");
  EXPECT_NO_THROW(r = env->step(nan_action));
  std::vector<double> inf_action(7, 0.0);
  inf_action[0] = INFINITY;
  EXPECT_NO_THROW(r = env->step(inf_action));
  EXPECT_EQ(env->rejected_actions(), 3u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(env->applied_action()[i], 0.0);
  // Finite out-of-range actions are clipped.
  r = env->step({5, -5, 0.5, 0, 0, 0, 2});
  EXPECT_EQ(env->rejected_actions(), 3u);
  EXPECT_EQ(r.info.metrics.count("action_rejected"), 0u);
  EXPECT_EQ(env->applied_action(), (std::vector<double>{1, -1, 0.5, 0, 0, 0, 1}));
  EXPECT_EQ(env->arm().velocity_controller().target()[0], 0.5);
  EXPECT_EQ(env->arm().velocity_controller().target()[1], -0.5);
}

TEST(Envs, HorizonTruncatesAndTheTerminalTreatmentIsASetting) {
  qs::TaskConfig three;
  three.horizon = 3;
  three.horizon_is_terminal = false;
  auto env = make("door", "panda", three);
  env->reset(0);
  const std::vector<double> zero(8, 0.0);
  EXPECT_FALSE(env->step(zero).truncated);
  EXPECT_FALSE(env->step(zero).truncated);
  auto r = env->step(zero);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  // The default is robosuite v1.3's (done at the horizon), what the paper's code stored.
  qs::TaskConfig one_terminal;
  EXPECT_TRUE(one_terminal.horizon_is_terminal);
  one_terminal.horizon = 1;
  auto env2 = make("door", "panda", one_terminal);
  env2->reset(0);
  r = env2->step(zero);
  EXPECT_TRUE(r.truncated);
  EXPECT_TRUE(r.terminated);
}

// The tracking loop (a stiff arm's controller) follows a constant joint-velocity command within
// 10 % after 0.5 s, for every joint, with gravity on; the other joints hold still (the door is
// moved out of reach so nothing is touched).
TEST(Controller, TrackingLoopTracksConstantVelocityOnEveryJoint) {
  for (const std::string robot : {"panda", "ur5e"}) {
    qs::TaskConfig c;
    c.arm_controller = qs::ArmController::kTracking;
    auto env = make("door", robot, c);
    auto* door = dynamic_cast<qs::DoorEnv*>(env.get());
    ASSERT_NE(door, nullptr);
    ASSERT_LT(env->model()->opt.gravity[2], -9.0);
    const size_t n = env->arm().dof();
    for (size_t j = 0; j < n; ++j) {
      for (double sign : {1.0, -1.0}) {
        env->reset(5);
        door->place_door(3.0, 3.0, 0.0);
        env->forward();
        std::vector<double> a(env->spec().action_space.dim(), 0.0);
        a[j] = 0.6 * sign;                          // 0.3 rad/s
        for (int t = 0; t < 10; ++t) env->step(a);  // 0.5 s
        const double v = env->data()->qvel[env->arm().dof_address()[j]];
        EXPECT_NEAR(v, 0.3 * sign, 0.03) << robot << " joint " << j;
        for (size_t k = 0; k < n; ++k) {
          if (k != j) {
            EXPECT_NEAR(env->data()->qvel[env->arm().dof_address()[k]], 0.0, 0.03)
                << robot << " " << k;
          }
        }
      }
    }
  }
}

// kp = g x torque range: g = 0.03 for robosuite's default controller, 3 for the stiff loops.
TEST(Controller, GainFactorPerLoop) {
  auto panda = make("door", "panda");
  EXPECT_DOUBLE_EQ(panda->arm().velocity_controller().kp()[0], 0.03 * 160.0);
  qs::TaskConfig tracking;
  tracking.arm_controller = qs::ArmController::kTracking;
  auto ur = make("door", "ur5e", tracking);
  EXPECT_DOUBLE_EQ(ur->arm().velocity_controller().kp()[2], 900.0);
  EXPECT_DOUBLE_EQ(ur->arm().velocity_controller().kp()[3], 168.0);
  qs::TaskConfig v2;
  v2.arm_controller = qs::ArmController::kStiffClipped;
  EXPECT_DOUBLE_EQ(make("door", "panda", v2)->arm().velocity_controller().kp()[6], 72.0);
}

TEST(Controller, ClipsTorqueAndCompensatesGravity) {
  qs::JointVelocityController c({-0.01, -10}, {0.01, 10}, 0.5);
  const double target[2] = {1000.0, 0.0};
  c.set_target(target);
  const double qvel[2] = {0.0, 0.0};
  const double bias[2] = {0.0, 3.0};
  double tau[2];
  c.update(qvel, bias, tau);
  EXPECT_EQ(tau[0], 0.01);          // 0.03 * 0.02 * 1000 * 1.006 > 0.01: clipped to the range
  EXPECT_NEAR(tau[1], 3.0, 1e-12);  // zero error: pure bias compensation
}

namespace {

// The first torque of a fresh one-joint controller (torque range +-1e5) with setpoint 0.45 rad/s,
// for a joint measured at `velocity` (bias 0). First step: de = e, so tau = (kp + ki + kd) e.
double first_torque(qs::ArmController kind, double velocity) {
  qs::JointVelocityController c({-1e5}, {1e5}, 0.5, kind);
  const double target[1] = {0.45}, bias[1] = {0.0}, qvel[1] = {velocity};
  c.set_target(target);
  double tau[1];
  c.update(qvel, bias, tau);
  return tau[0];
}

double first_step_gain(double g) { return 1.006 * g * 2e5; }

}  // namespace

// robosuite v1.3's default controller forms the error from the raw measured velocity: a joint
// at 2 rad/s is braked harder than one at 0.5 rad/s. Task version 2's loop (stiff_clipped)
// clipped the measured velocity to +-0.5 first, so it braked both alike.
TEST(Controller, RobosuiteUsesTheRawVelocityTheVersion2LoopClippedIt) {
  const auto robosuite = qs::ArmController::kRobosuite;
  EXPECT_NEAR(first_torque(robosuite, 2.0), -1.55 * first_step_gain(0.03), 1e-6);
  EXPECT_NEAR(first_torque(robosuite, 0.5), -0.05 * first_step_gain(0.03), 1e-6);
  const auto v2 = qs::ArmController::kStiffClipped;
  EXPECT_DOUBLE_EQ(first_torque(v2, 2.0), first_torque(v2, 0.5));
  EXPECT_NEAR(first_torque(v2, 2.0), -0.05 * first_step_gain(3.0), 1e-6);
  EXPECT_NEAR(first_torque(qs::ArmController::kTracking, 0.6), -0.15 * first_step_gain(3.0), 1e-6);
}

// On the UR5e, a = +1 on wrist 3 held for 4 s: the tracking loop holds the joint at its
// 0.5 rad/s setpoint, as a driver must (|v| <= 0.5 * 1.05 + 0.01), and gets there within
// 3 control steps; robosuite's soft loop is still below 90 % of it after one control step
// (robosuite_v131.md section 2: an arm that answers over ~10 control steps).
TEST(Controller, TrackingArmHoldsTheSetpointRobosuitesRisesSlowly) {
  auto run = [](qs::ArmController kind, std::vector<double>* speeds) {
    qs::TaskConfig c;
    c.arm_controller = kind;
    auto env = make("door", "ur5e", c);
    env->reset(0);
    std::vector<double> action(env->spec().action_space.dim(), 0.0);
    action[5] = 1.0;  // wrist 3; the gripper (last) holds
    qs::ArmState state;
    for (int k = 0; k < 80; ++k) {
      env->step(action);
      env->arm().read(&state);
      speeds->push_back(std::abs(state.velocity[5]));
    }
  };
  std::vector<double> robosuite, tracking;
  run(qs::ArmController::kRobosuite, &robosuite);
  run(qs::ArmController::kTracking, &tracking);
  EXPECT_LT(robosuite[0], 0.45);
  EXPECT_GT(tracking[2], 0.45);
  EXPECT_LE(*std::max_element(tracking.begin(), tracking.end()), 0.5 * 1.05 + 0.01);
  EXPECT_NEAR(tracking.back(), 0.5, 0.02) << "the tracking arm must reach its setpoint";
  std::printf(
      "wrist 3 after 1 / 3 / 80 control steps: robosuite %.3f / %.3f / %.3f, tracking "
      "%.3f / %.3f / %.3f rad/s\n",
      robosuite[0], robosuite[2], robosuite.back(), tracking[0], tracking[2], tracking.back());
}

TEST(Controller, ArmControllerParameterSelectsTheLoopAndRejectsOthers) {
  qavatar_msgs::Parameters p("test");
  qs::declare_task_parameters(p, "env.");
  EXPECT_EQ(qs::task_config_from_parameters(p, "env.").arm_controller,
            qs::ArmController::kRobosuite);
  p.set_override("env.arm_controller:=tracking");
  EXPECT_EQ(qs::task_config_from_parameters(p, "env.").arm_controller,
            qs::ArmController::kTracking);
  p.set_override("env.arm_controller:=stiff_clipped");
  EXPECT_EQ(qs::task_config_from_parameters(p, "env.").arm_controller,
            qs::ArmController::kStiffClipped);
  const std::string e = config_error([&] { p.set_override("env.arm_controller:=pid"); });
  EXPECT_NE(e.find("env.arm_controller"), std::string::npos) << e;
}

// The integral sums the error per physics step (no dt) and the derivative averages only the
// entries filled since the reset: after k steps (k <= 5) it is the mean of k differences.
TEST(Controller, DerivativeAveragesOnlyFilledEntriesAfterAReset) {
  qs::JointVelocityController c({-1e9}, {1e9}, 0.5);
  const double target[1] = {0.04}, bias[1] = {0.0};
  c.set_target(target);
  const double kp = 0.03 * 2e9, ki = 0.005 * kp, kd = 0.001 * kp;
  // Measured velocities 0, 0.01, 0.02, 0.03 in the first 4 physics steps: errors 0.04 .. 0.01
  // and differences 0.04 (from the reset's 0), -0.01, -0.01, -0.01.
  const double measured[4] = {0.0, 0.01, 0.02, 0.03};
  const double errors[4] = {0.04, 0.03, 0.02, 0.01};
  const double deltas[4] = {0.04, -0.01, -0.01, -0.01};
  double summed = 0.0, delta_sum = 0.0;
  for (int k = 0; k < 4; ++k) {
    double tau[1];
    c.update(&measured[k], bias, tau);
    summed += errors[k];
    delta_sum += deltas[k];
    const double expected = kp * errors[k] + ki * summed + kd * delta_sum / (k + 1);
    EXPECT_NEAR(tau[0], expected, 1e-6 * std::abs(expected)) << "physics step " << k + 1;
  }
  // A reset empties the ring: the next step's derivative is its own difference again.
  c.reset();
  c.set_target(target);
  double tau[1];
  const double zero[1] = {0.0};
  c.update(zero, bias, tau);
  EXPECT_NEAR(tau[0], kp * 0.04 + ki * 0.04 + kd * 0.04, 1e-6 * tau[0]);
}

// Anti-windup: once any joint's torque is clipped, no joint integrates on the next step.
TEST(Controller, AClippedJointFreezesEveryJointsIntegral) {
  qs::JointVelocityController c({-1e-3, -1e9}, {1e-3, 1e9}, 0.5);
  const double target[2] = {100.0, 0.1}, bias[2] = {0.0, 0.0}, qvel[2] = {0.0, 0.0};
  c.set_target(target);
  const double kp1 = 0.03 * 2e9, ki1 = 0.005 * kp1;
  double tau[2];
  c.update(qvel, bias, tau);  // joint 0 saturates; joint 1 integrates 0.1 on this step
  ASSERT_EQ(tau[0], 1e-3);
  c.update(qvel, bias, tau);  // frozen: joint 1's sum stays 0.1 (de = 0 now)
  EXPECT_NEAR(tau[1], kp1 * 0.1 + ki1 * 0.1 + 0.001 * kp1 * 0.05, 1e-6 * tau[1]);
}

namespace {

struct Trajectory {
  std::vector<double> values;  // observations, rewards and terminated flags, concatenated
};

Trajectory rollout(qs::SimEnv& env, uint64_t seed, int steps) {
  Trajectory t;
  auto obs = env.reset(seed);
  t.values.insert(t.values.end(), obs.begin(), obs.end());
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> a(env.spec().action_space.dim());
  for (int i = 0; i < steps; ++i) {
    for (auto& x : a) x = u(rng);
    auto r = env.step(a);
    t.values.insert(t.values.end(), r.observation.begin(), r.observation.end());
    t.values.push_back(r.reward);
    t.values.push_back(r.terminated ? 1.0 : 0.0);  // keep stepping: all `steps` are compared
  }
  return t;
}

bool bit_identical(const Trajectory& a, const Trajectory& b) {
  return a.values.size() == b.values.size() &&
         std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)) == 0;
}

}  // namespace

TEST(Determinism, SameSeedGivesBitIdenticalTrajectories) {
  for (const auto& [task, robot] :
       std::vector<std::pair<std::string, std::string>>{{"door", "ur5e"}, {"wipe", "panda"}}) {
    auto e1 = make(task, robot);
    auto e2 = make(task, robot);
    const Trajectory a = rollout(*e1, 42, 200);
    const Trajectory b = rollout(*e2, 42, 200);
    ASSERT_EQ(a.values.size(), (200 + 1) * e1->spec().observation_space.dim() + 200 * 2);
    EXPECT_TRUE(bit_identical(a, b)) << task << "/" << robot;
    // Reusing the first env (after an episode that changed its state) gives the same again.
    rollout(*e1, 7, 30);
    EXPECT_TRUE(bit_identical(a, rollout(*e1, 42, 200))) << task << "/" << robot;
    EXPECT_FALSE(bit_identical(a, rollout(*e2, 43, 200))) << task << "/" << robot;
  }
}

TEST(Determinism, DifferentSeedsMoveTheDoorAndTheMarkers) {
  auto door = make("door", "ur5e");
  const auto o1 = door->reset(1);
  const auto p1 = dynamic_cast<qs::DoorEnv&>(*door).door_placement();
  const auto o2 = door->reset(2);
  const auto p2 = dynamic_cast<qs::DoorEnv&>(*door).door_placement();
  EXPECT_NE(o1[0], o2[0]);  // door_pos_x
  EXPECT_NE(p1[2], p2[2]);  // yaw
  for (uint64_t s = 0; s < 20; ++s) {
    door->reset(s);
    const auto p = dynamic_cast<qs::DoorEnv&>(*door).door_placement();
    EXPECT_GE(p[0], -0.2 + 0.07);
    EXPECT_LE(p[0], -0.2 + 0.09);
    EXPECT_GE(p[1], -0.35 - 0.01);
    EXPECT_LE(p[1], -0.35 + 0.01);
    EXPECT_GE(p[2], -M_PI / 2 - 0.25);
    EXPECT_LE(p[2], -M_PI / 2);
  }
  auto wipe = make("wipe", "panda");
  auto& w = dynamic_cast<qs::WipeEnv&>(*wipe);
  wipe->reset(1);
  const auto m1 = w.marker(0);
  const auto m1_last = w.marker(99);
  wipe->reset(2);
  EXPECT_NE(m1[0], w.marker(0)[0]);
  EXPECT_NE(m1_last[1], w.marker(99)[1]);
  // Consecutive markers are 5 mm apart and stay inside the sampling area.
  for (int i = 1; i < 100; ++i) {
    const double dx = w.marker(i)[0] - w.marker(i - 1)[0], dy = w.marker(i)[1] - w.marker(i - 1)[1];
    EXPECT_NEAR(std::hypot(dx, dy), 0.005, 1e-9);
    EXPECT_LE(std::abs(w.marker(i)[0] - 0.15), 0.25 * 0.6 - 0.02 + 1e-12);
    EXPECT_LE(std::abs(w.marker(i)[1]), 0.4 * 0.6 - 0.02 + 1e-12);
  }
}
