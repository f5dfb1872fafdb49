// sim_node's ros2_control arm face (docs/real_arm.md, "The ros2_control interface") from the
// outside: it against `qavatar driver-check --interface ros2_control`; the whole loop with
// policy_node commanding through it (deploy mode, weights published here); and a ROS 2-style
// writer (plain Fast DDS, no qavatar type hash) commanding it, with invalid commands rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>

#include "../hostile/hostile_client.hpp"
#include "driver_check_output.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/serialization.hpp"
#include "qavatar_msgs/testing/child_process.hpp"

namespace qm = qavatar_msgs;
namespace qst = qavatar_system_tests;
using qm::testing::Child;
using qm::testing::parse_stats;
using namespace std::chrono_literals;

namespace {

std::vector<std::string> with_params(const std::vector<std::string>& params) {
  std::vector<std::string> args;
  for (const auto& p : params) {
    args.push_back("-p");
    args.push_back(p);
  }
  return args;
}

std::unique_ptr<Child> start(const char* exe, const std::vector<std::string>& params, int domain,
                             const std::string& ready) {
  auto c = std::make_unique<Child>(exe, with_params(params), domain);
  EXPECT_EQ(c->read_until(ready), ready);
  return c;
}

std::map<std::string, uint64_t> stop(Child& node, const std::string& name) {
  node.signal(SIGINT);
  const std::string line = node.read_until(name + " stats");
  EXPECT_EQ(node.wait(20s), 0) << line;
  return parse_stats(line);
}

const std::vector<std::string> kSimRos2 = {"mode:=realtime", "interface:=ros2_control",
                                           "task:=door", "robot:=ur5e"};

// The latest JointState on /joint_states as the test sees it (best effort: matches any writer).
struct JointStates {
  std::mutex m;
  uint64_t count = 0;
  std::vector<std::string> names;
  std::vector<double> velocity;
  std::unique_ptr<qm::Subscription<sensor_msgs::msg::JointState>> sub;

  explicit JointStates(qm::Node& node, const std::string& topic = "/joint_states") {
    sub = node.create_subscription<sensor_msgs::msg::JointState>(
        topic, qm::Qos::sensor_data(), [this](const sensor_msgs::msg::JointState& s) {
          std::lock_guard<std::mutex> lock(m);
          ++count;
          names = s.name();
          velocity = s.velocity();
        });
  }
  double max_abs_velocity() {
    std::lock_guard<std::mutex> lock(m);
    double v = velocity.empty() ? NAN : 0.0;
    for (double x : velocity) v = std::max(v, std::abs(x));
    return v;
  }
  uint64_t received() {
    std::lock_guard<std::mutex> lock(m);
    return count;
  }
  double velocity_of(const std::string& joint) {
    std::lock_guard<std::mutex> lock(m);
    for (size_t i = 0; i < names.size() && i < velocity.size(); ++i)
      if (names[i] == joint) return velocity[i];
    return NAN;
  }
};

using qavatar_system_tests::failed_rows;

TEST(Ros2Control, SimNodeNeedsRealtime) {
  const int domain = qm::testing::private_domain(11);
  Child sim(QAVATAR_SIM_NODE, with_params({"interface:=ros2_control"}), domain,
            /*merge_stderr=*/true);
  std::string out;
  for (std::string line = sim.read_line(); !line.empty(); line = sim.read_line()) out += line;
  EXPECT_EQ(sim.wait(20s), 2) << out;
  EXPECT_NE(out.find("needs mode 'realtime'"), std::string::npos) << out;
}

// sim_node's setpoint saturates at 0.5 rad/s: checked at that limit (`--velocity-limit 0.5`, as
// for a UR in a reduced-speed mode) and with the tracking arm controller, it meets every check.
TEST(Ros2Control, SimNodeWithTheTrackingArmControllerPassesDriverCheckAtItsLimit) {
  const int domain = qm::testing::private_domain(16);
  std::vector<std::string> params = kSimRos2;
  params.push_back("arm_controller:=tracking");
  auto sim = start(QAVATAR_SIM_NODE, params, domain, "sim_node ready");
  const auto [code, out] = qavatar_system_tests::driver_check(
      domain, {"/", "--interface", "ros2_control", "--duration", "3", "--velocity-limit", "0.5"});
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("velocity limit 0.500 rad/s"), std::string::npos) << out;
  EXPECT_NE(out.find("all 12 checks passed"), std::string::npos) << out;
  const auto stats = stop(*sim, "sim_node");
  EXPECT_GE(stats.at("rejected_actions"), 4u);
  EXPECT_GT(stats.at("commands_received"), 40u);
}

// With robosuite's default controller (the trained tasks' soft arm) at the UR's limit (pi
// rad/s): the structural checks pass, and only response rows fail. sim_node turns rad/s into its
// normalised action (/ 0.5 rad/s) clipped to [-1, 1], so commanded at the UR's limit or at 4x it
// wrist 3 reaches about 0.68 rad/s (the integral's overshoot of 0.5), below the half of pi the
// clamp check asks for; and the soft arm does not stop within the watchdog's 0.6 s.
TEST(Ros2Control, SimNodeWithRobosuitesSoftArmFailsOnlyResponseRowsAtTheUrLimit) {
  const int domain = qm::testing::private_domain(12);
  auto sim = start(QAVATAR_SIM_NODE, kSimRos2, domain, "sim_node ready");
  const auto [code, out] = qavatar_system_tests::driver_check(
      domain, {"/", "--interface", "ros2_control", "--duration", "3"});
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("state on /joint_states"), std::string::npos) << out;
  EXPECT_NE(out.find("commands of 6 values"), std::string::npos) << out;
  const std::vector<std::string> failed = failed_rows(out);
  bool clamp = false, watchdog = false;
  for (const auto& row : failed) {
    EXPECT_TRUE(qavatar_system_tests::is_response_row(row)) << row << "\n" << out;
    clamp = clamp || row.rfind("out-of-range command clamped", 0) == 0;
    watchdog = watchdog || row.rfind("watchdog hold after commands stop", 0) == 0;
  }
  EXPECT_TRUE(clamp) << out;
  EXPECT_TRUE(watchdog) << out;
  const auto stats = stop(*sim, "sim_node");
  EXPECT_GE(stats.at("rejected_actions"), 4u);  // NaN, Inf, oversized, undersized
  EXPECT_GT(stats.at("watchdog_holds"), 0u);
  EXPECT_GT(stats.at("commands_received"), 40u);
  EXPECT_EQ(stats.at("command_type_mismatches"), 0u);
  EXPECT_EQ(stats.at("stale_actions"), 0u);
}

// A deterministic actor for Door/UR5e-sized observations: obs_dim -> 16 -> 2 * act_dim.
qm::msg::PolicyWeights actor_weights(uint32_t obs_dim, uint32_t act_dim, uint64_t version) {
  qm::msg::PolicyWeights w;
  w.version(version);
  w.architecture("tanh_gaussian_mlp_relu");
  w.layer_sizes({obs_dim, 16, 2 * act_dim});
  std::vector<float> v;
  const size_t n = obs_dim * 16 + 16 + 16 * 2 * act_dim + 2 * act_dim;
  for (size_t i = 0; i < n; ++i) v.push_back(0.05f * static_cast<float>(i % 7) - 0.1f);
  w.values(v);
  return w;
}

// policy_node -> sim_node through the ros2_control face only: the policy node publishes
// Float64MultiArray, the sim takes no Action. Before the weights the sim's watchdog holds every
// step; after them no step is held and the arm moves.
TEST(Ros2Control, PolicyNodeDrivesSimNodeThroughForwardVelocityCommands) {
  const int domain = qm::testing::private_domain(13);
  qm::Node test("ros2_control_test", qm::NodeOptions{domain});
  std::mutex m;
  qm::msg::EnvSpec spec;
  bool have_spec = false;
  uint32_t last_step = 0;
  auto spec_sub = test.create_subscription<qm::msg::EnvSpec>("/ur5e/env_spec", qm::Qos::latched(),
                                                             [&](const qm::msg::EnvSpec& s) {
                                                               std::lock_guard<std::mutex> lock(m);
                                                               spec = s;
                                                               have_spec = true;
                                                             });
  auto obs_sub = test.create_subscription<qm::msg::Observation>(
      "/ur5e/observation", qm::Qos::reliable(), [&](const qm::msg::Observation& o) {
        std::lock_guard<std::mutex> lock(m);
        last_step = std::max(last_step, o.step());
      });
  std::vector<double> command;
  uint64_t commands = 0;
  auto cmd_sub = test.create_subscription<std_msgs::msg::Float64MultiArray>(
      "/forward_velocity_controller/commands", qm::Qos::sensor_data(),
      [&](const std_msgs::msg::Float64MultiArray& c) {
        std::lock_guard<std::mutex> lock(m);
        command = c.data();
        ++commands;
      });
  JointStates js(test);
  auto weights =
      test.create_publisher<qm::msg::PolicyWeights>("/qavatar/policy", qm::Qos::latched());

  auto sim = start(QAVATAR_SIM_NODE, kSimRos2, domain, "sim_node ready");
  auto policy = start(QAVATAR_POLICY_NODE, {"interface:=ros2_control", "mode:=deploy"}, domain,
                      "policy_node ready");
  ASSERT_TRUE(qst::eventually(
      [&] {
        std::lock_guard<std::mutex> lock(m);
        return have_spec && last_step >= 20;  // the sim steps, held: no weights yet
      },
      30s));
  uint32_t steps_before;
  qm::msg::PolicyWeights w;
  {
    std::lock_guard<std::mutex> lock(m);
    EXPECT_EQ(spec.task(), "door");
    EXPECT_EQ(spec.act_dim(), 7u);  // Door/UR5e: 6 joints + the gripper
    w = actor_weights(spec.obs_dim(), spec.act_dim(), 3);
    EXPECT_EQ(commands, 0u);  // deploy mode: nothing before weights
  }
  ASSERT_TRUE(weights->wait_for_matched(1, 20s));
  {
    std::lock_guard<std::mutex> lock(m);
    steps_before = last_step;  // steps done when the weights leave (all of them holds)
  }
  ASSERT_TRUE(weights->publish(w));
  // The arm moves under the policy's setpoints (|v| well above the idle hold's 0.05 rad/s).
  EXPECT_TRUE(qst::eventually([&] { return js.max_abs_velocity() > 0.05; }, 20s));
  std::this_thread::sleep_for(4s);
  {
    std::lock_guard<std::mutex> lock(m);
    EXPECT_GT(commands, 60u);
    ASSERT_EQ(command.size(), 6u);  // the arm part only: no gripper on this interface
    for (double v : command) EXPECT_LE(std::abs(v), 0.5 + 1e-9);  // x 0.5 rad/s
  }
  EXPECT_GT(js.max_abs_velocity(), 0.05);
  const auto sim_stats = stop(*sim, "sim_node");
  const auto policy_stats = stop(*policy, "policy_node");
  // Held until the weights came (and the few periods they took to arrive), never after.
  EXPECT_GE(sim_stats.at("steps"), steps_before + 60u);
  EXPECT_GE(sim_stats.at("watchdog_holds"), steps_before);
  EXPECT_LE(sim_stats.at("watchdog_holds"), steps_before + 4u)
      << "steps before the weights: " << steps_before;
  EXPECT_EQ(sim_stats.at("rejected_actions"), 0u);
  EXPECT_GT(sim_stats.at("commands_received"), 60u);
  EXPECT_EQ(sim_stats.at("command_type_mismatches"), 0u);
  EXPECT_EQ(policy_stats.at("policy_version"), 3u);
  EXPECT_GT(policy_stats.at("answered"), 60u);
}

// A ROS 2 controller's writer: plain Fast DDS, our CDR of Float64MultiArray, no qavatar hash in
// USER_DATA (none, or ROS 2's own key) -> sim_node takes it (wrist 3 moves); NaN and wrong-size
// commands are rejected and counted, and the arm holds.
// (With the tracking arm controller, sim_node as a driver stand-in: robosuite's soft default arm
// takes seconds to settle under 0.05 rad/s after a command stops, which would blur "nothing
// applied" below.)
TEST(Ros2Control, Ros2WritersWithoutOurHashCommandSimNodeAndBadCommandsAreRejected) {
  const int domain = qm::testing::private_domain(14);
  std::vector<std::string> params = kSimRos2;
  params.push_back("arm_controller:=tracking");
  auto sim = start(QAVATAR_SIM_NODE, params, domain, "sim_node ready");
  qm::Node node("observer", qm::NodeOptions{domain});
  JointStates js(node);
  const char* type = qm::TypeSupportOf<std_msgs::msg::Float64MultiArray>::kName;
  auto bytes = [](std::vector<double> data) {
    std_msgs::msg::Float64MultiArray cmd;
    cmd.data(data);
    return qm::serialize(cmd);
  };
  const auto move = bytes({0, 0, 0, 0, 0, 0.3});
  qst::HostileParticipant ros2(domain);
  for (const std::string user_data : {"", "typehash=RIHS01_0123456789abcdef;"}) {
    auto w = ros2.raw_writer("rt/forward_velocity_controller/commands", type, {true, user_data});
    ASSERT_TRUE(w->wait_for_matched(1, 10.0));
    EXPECT_TRUE(qst::eventually(
        [&] {
          w->send(move);
          std::this_thread::sleep_for(20ms);
          return js.velocity_of("wrist_3_joint") > 0.2;
        },
        10s))
        << "USER_DATA '" << user_data << "'";
    // Silence: the watchdog holds.
    EXPECT_TRUE(qst::eventually([&] { return js.max_abs_velocity() < 0.05; }, 5s));
  }
  auto w = ros2.raw_writer("rt/forward_velocity_controller/commands", type, {true, ""});
  ASSERT_TRUE(w->wait_for_matched(1, 10.0));
  for (const auto& bad : {bytes({0, 0, 0, 0, 0.3, NAN}), bytes({0, 0, 0, 0, 0.3, 0, 0.3}),
                          bytes({0, 0, 0, 0, 0.3})}) {
    for (int i = 0; i < 10; ++i) {  // half a second at the control rate: nothing applied
      w->send(bad);
      std::this_thread::sleep_for(50ms);
      EXPECT_LT(js.max_abs_velocity(), 0.05);
    }
  }
  const auto stats = stop(*sim, "sim_node");
  EXPECT_GE(stats.at("rejected_actions"), 3u);  // each of the three, at least once
  EXPECT_GE(stats.at("commands_received"), 30u);
  EXPECT_EQ(stats.at("command_type_mismatches"), 0u);
  EXPECT_EQ(stats.at("command_decode_failures"), 0u);
}

// An explicit namespace prefixes the ros2_control topics of both nodes (/arm1/joint_states,
// /arm1/forward_velocity_controller/commands); the unprefixed ones stay silent. The policy node
// in training mode sends uniform actions before any weights, so the arm moves.
TEST(Ros2Control, AnExplicitNamespacePrefixesBothNodesRos2Topics) {
  const int domain = qm::testing::private_domain(15);
  qm::Node node("observer", qm::NodeOptions{domain});
  JointStates prefixed(node, "/arm1/joint_states"), bare(node, "/joint_states");
  std::vector<std::string> params = kSimRos2;
  params.push_back("namespace:=arm1");
  auto sim = start(QAVATAR_SIM_NODE, params, domain, "sim_node ready");
  auto policy = start(QAVATAR_POLICY_NODE, {"interface:=ros2_control", "namespace:=arm1"}, domain,
                      "policy_node ready");
  EXPECT_TRUE(qst::eventually([&] { return prefixed.max_abs_velocity() > 0.05; }, 20s));
  const auto sim_stats = stop(*sim, "sim_node");
  const auto policy_stats = stop(*policy, "policy_node");
  EXPECT_EQ(bare.received(), 0u);
  EXPECT_GT(sim_stats.at("commands_received"), 0u);
  EXPECT_GT(policy_stats.at("random"), 0u);
}

}  // namespace
