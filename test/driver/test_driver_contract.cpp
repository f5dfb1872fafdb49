// The real-arm driver contract (docs/real_arm.md) from the outside: mock_arm_node on both
// interfaces and sim_node in realtime mode each pass `qavatar driver-check`; the checker fails
// a driver that misses the rate; a ROS 2-style writer (no qavatar type hash) drives the mock
// while one announcing another layout is refused; and the mock links no MuJoCo.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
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

std::unique_ptr<Child> start(const char* exe, const std::vector<std::string>& params, int domain,
                             const std::string& ready) {
  std::vector<std::string> args;
  for (const auto& p : params) {
    args.push_back("-p");
    args.push_back(p);
  }
  auto c = std::make_unique<Child>(exe, args, domain);
  EXPECT_EQ(c->read_until(ready), ready);
  return c;
}

// SIGINT, then the node's stats line; fails the test when it does not exit 0.
std::map<std::string, uint64_t> stop(Child& node, const std::string& name) {
  node.signal(SIGINT);
  const std::string line = node.read_until(name + " stats");
  EXPECT_EQ(node.wait(20s), 0) << line;
  return parse_stats(line);
}

using qavatar_system_tests::CheckResult;
using qavatar_system_tests::driver_check;

TEST(DriverContract, MockArmQavatarInterfacePassesDriverCheck) {
  const int domain = qm::testing::private_domain(1);
  auto mock = start(QAVATAR_MOCK_ARM_NODE, {"robot:=ur5e"}, domain, "mock_arm_node ready");
  const CheckResult r = driver_check(domain, {"ur5e", "--duration", "3"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("all 12 checks passed"), std::string::npos) << r.output;
  const auto stats = stop(*mock, "mock_arm_node");
  EXPECT_GE(stats.at("rejected_commands"), 4u);  // NaN, Inf, oversized, undersized
  EXPECT_GT(stats.at("clamped_commands"), 0u);
  EXPECT_GT(stats.at("watchdog_holds"), 0u);
  EXPECT_EQ(stats.at("type_mismatches"), 0u);
}

TEST(DriverContract, MockArmRos2ControlInterfacePassesDriverCheck) {
  const int domain = qm::testing::private_domain(2);
  auto mock =
      start(QAVATAR_MOCK_ARM_NODE, {"interface:=ros2_control"}, domain, "mock_arm_node ready");
  const CheckResult r =
      driver_check(domain, {"/", "--interface", "ros2_control", "--duration", "3"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("state on /joint_states"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/forward_velocity_controller/commands"), std::string::npos);
  EXPECT_NE(r.output.find("all 12 checks passed"), std::string::npos) << r.output;
  const auto stats = stop(*mock, "mock_arm_node");
  EXPECT_GE(stats.at("rejected_commands"), 4u);
  EXPECT_GT(stats.at("clamped_commands"), 0u);
}

TEST(DriverContract, MockArmRos2ControlUnderANamespacePassesDriverCheck) {
  const int domain = qm::testing::private_domain(3);
  auto mock = start(QAVATAR_MOCK_ARM_NODE, {"interface:=ros2_control", "namespace:=arm1"}, domain,
                    "mock_arm_node ready");
  const CheckResult r =
      driver_check(domain, {"arm1", "--interface", "ros2_control", "--duration", "2"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("state on /arm1/joint_states"), std::string::npos) << r.output;
  stop(*mock, "mock_arm_node");
}

using qavatar_system_tests::failed_rows;

// sim_node with robosuite's default controller (the trained tasks' soft arm: kp 0.03 x torque
// range, an answer over ~10 control periods, the integral overshooting 0.5 rad/s to ~0.65) is
// not a driver stand-in: it passes every structural check (subscriber, rate, jitter, finite
// state, idle hold, malformed commands) but fails response rows: the joint runs past the
// 0.5 rad/s limit, and it does not stop within the watchdog's 0.6 s (docs/real_arm.md, "sim_node
// against the contract"). This test pins that; the tracking loop below meets the contract.
TEST(DriverContract, SimNodeWithRobosuitesSoftArmFailsOnlyResponseRows) {
  const int domain = qm::testing::private_domain(4);
  auto sim = start(QAVATAR_SIM_NODE, {"mode:=realtime", "task:=door", "robot:=ur5e"}, domain,
                   "sim_node ready");
  const CheckResult r = driver_check(domain, {"ur5e", "--duration", "3"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const std::vector<std::string> failed = failed_rows(r.output);
  bool watchdog = false, limit = false;
  for (const auto& row : failed) {
    EXPECT_TRUE(qavatar_system_tests::is_response_row(row)) << row << "\n" << r.output;
    watchdog = watchdog || row.rfind("watchdog hold after commands stop", 0) == 0;
    limit = limit || row.rfind("velocity within the limit", 0) == 0;
  }
  EXPECT_TRUE(watchdog) << r.output;
  EXPECT_TRUE(limit) << r.output;
  const auto stats = stop(*sim, "sim_node");
  EXPECT_GE(stats.at("rejected_actions"), 4u);  // NaN, Inf, oversized, undersized
  EXPECT_GT(stats.at("watchdog_holds"), 0u);
  EXPECT_EQ(stats.at("stale_actions"), 0u);  // driver-check followed the episode
}

// With the tracking arm controller (`arm_controller:=tracking`: the velocity loop uses the
// measured velocity, as an arm's own controller does) sim_node meets the whole contract.
TEST(DriverContract, SimNodeWithTheTrackingArmControllerPassesDriverCheck) {
  const int domain = qm::testing::private_domain(8);
  auto sim = start(QAVATAR_SIM_NODE,
                   {"mode:=realtime", "task:=door", "robot:=ur5e", "arm_controller:=tracking"},
                   domain, "sim_node ready");
  const CheckResult r = driver_check(domain, {"ur5e", "--duration", "3"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("all 12 checks passed"), std::string::npos) << r.output;
  const auto stats = stop(*sim, "sim_node");
  EXPECT_GE(stats.at("rejected_actions"), 4u);
  EXPECT_GT(stats.at("watchdog_holds"), 0u);
}

TEST(DriverContract, DriverCheckFailsADriverThatMissesTheRate) {
  const int domain = qm::testing::private_domain(5);
  auto mock = start(QAVATAR_MOCK_ARM_NODE, {"rate_hz:=8"}, domain, "mock_arm_node ready");
  const CheckResult r = driver_check(domain, {"ur5e", "--duration", "2"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("state rate"), std::string::npos);
  EXPECT_NE(r.output.find("FAIL"), std::string::npos) << r.output;
  stop(*mock, "mock_arm_node");
}

TEST(DriverContract, DriverCheckUsageErrorsExit2) {
  const int domain = qm::testing::private_domain(6);
  EXPECT_EQ(driver_check(domain, {}).exit_code, 2);
  EXPECT_EQ(driver_check(domain, {"ur5e", "--interface", "canopen"}).exit_code, 2);
  EXPECT_EQ(driver_check(domain, {"ur5e", "--duration", "-1"}).exit_code, 2);
  // A speed limit is the ros2_control interface's (the qavatar one's is the action scale).
  const CheckResult limit = driver_check(domain, {"ur5e", "--velocity-limit", "0.5"});
  EXPECT_EQ(limit.exit_code, 2);
  EXPECT_NE(limit.output.find("--velocity-limit applies to --interface ros2_control"),
            std::string::npos)
      << limit.output;
  EXPECT_EQ(
      driver_check(domain, {"/", "--interface", "ros2_control", "--velocity-limit", "0"}).exit_code,
      2);
  EXPECT_EQ(driver_check(domain, {"--help"}).exit_code, 0);
}

// What a ROS 2 node sends: our CDR of Float64MultiArray from a plain Fast DDS writer whose
// USER_DATA has no qavatar hash (none, or ROS 2's own typehash key) -> the mock moves. A writer
// announcing another qavatar layout under the same name is refused.
TEST(DriverContract, Ros2WritersWithoutOurHashDriveTheMockAndOtherLayoutsAreRefused) {
  const int domain = qm::testing::private_domain(7);
  auto mock =
      start(QAVATAR_MOCK_ARM_NODE, {"interface:=ros2_control"}, domain, "mock_arm_node ready");
  qm::Node node("observer", qm::NodeOptions{domain});
  std::mutex m;
  double wrist3_velocity = 0.0;
  auto sub = node.create_subscription<sensor_msgs::msg::JointState>(
      "/joint_states", qm::Qos::sensor_data(), [&](const sensor_msgs::msg::JointState& s) {
        std::lock_guard<std::mutex> lock(m);
        for (size_t i = 0; i < s.name().size(); ++i)
          if (s.name()[i] == "wrist_3_joint") wrist3_velocity = s.velocity()[i];
      });
  auto velocity = [&] {
    std::lock_guard<std::mutex> lock(m);
    return wrist3_velocity;
  };
  std_msgs::msg::Float64MultiArray cmd;
  cmd.data({0, 0, 0, 0, 0, 0.3});
  const std::vector<uint8_t> bytes = qm::serialize(cmd);
  const char* type = qm::TypeSupportOf<std_msgs::msg::Float64MultiArray>::kName;
  qst::HostileParticipant ros2(domain);
  for (const std::string user_data : {"", "typehash=RIHS01_0123456789abcdef;"}) {
    auto w = ros2.raw_writer("rt/forward_velocity_controller/commands", type, {true, user_data});
    ASSERT_TRUE(w->wait_for_matched(1, 10.0));
    EXPECT_TRUE(qst::eventually(
        [&] {
          w->send(bytes);
          std::this_thread::sleep_for(20ms);
          return std::abs(velocity() - 0.3) < 1e-9;
        },
        10s))
        << "USER_DATA '" << user_data << "'";
    // Silence: the watchdog holds.
    EXPECT_TRUE(qst::eventually([&] { return velocity() == 0.0; }, 5s));
  }
  {
    auto w = ros2.raw_writer("rt/forward_velocity_controller/commands", type,
                             {true, qm::type_hash_user_data("00000000000000000000000000000000")});
    ASSERT_TRUE(w->wait_for_matched(1, 10.0));
    for (int i = 0; i < 20; ++i) {
      w->send(bytes);
      std::this_thread::sleep_for(20ms);
      EXPECT_EQ(velocity(), 0.0);
    }
  }
  const auto stats = stop(*mock, "mock_arm_node");
  EXPECT_GE(stats.at("type_mismatches"), 1u);
  EXPECT_GE(stats.at("commands_received"), 2u);
}

// The mock is a driver without the simulator: it must not link MuJoCo (nor LibTorch).
TEST(DriverContract, MockArmNodeLinksNoMujoco) {
  FILE* p = popen((std::string("ldd ") + QAVATAR_MOCK_ARM_NODE).c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, p) != nullptr) out += buf;
  EXPECT_EQ(pclose(p), 0) << out;
  EXPECT_NE(out.find("libfastrtps"), std::string::npos) << out;
  EXPECT_EQ(out.find("mujoco"), std::string::npos) << out;
  EXPECT_EQ(out.find("torch"), std::string::npos) << out;
}

}  // namespace
