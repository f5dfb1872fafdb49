// Separate processes over the runtime: no loss, no duplicates, late joiners, clean shutdown,
// and exit code 2 with one clear line on bad configuration.
#include <gtest/gtest.h>

#include <mutex>

#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/testing/child_process.hpp"

namespace qm = qavatar_msgs;
using namespace std::chrono_literals;

namespace {

const std::string kPeer = QAVATAR_TEST_PEER;
const std::string kData = QAVATAR_TEST_DATA;

TEST(MultiProcess, TenThousandTransitionsNoneLostNoneDuplicated) {
  const int domain = qavatar_msgs::testing::private_domain();
  qm::Node node("receiver", {domain, ""});
  std::mutex mutex;
  std::vector<uint32_t> steps;
  auto sub = node.create_subscription<qm::msg::Transition>(
      "/test/transition", qm::Qos::reliable_keep_all(), [&](const qm::msg::Transition& t) {
        std::lock_guard<std::mutex> lock(mutex);
        steps.push_back(t.step());
      });
  qavatar_msgs::testing::Child peer(kPeer, {"-p", "mode:=transitions", "-p", "count:=10000"},
                                    domain);
  EXPECT_EQ(peer.read_line(), "done");
  EXPECT_EQ(peer.wait(30s), 0);
  ASSERT_TRUE(qm::detail::wait_until_count(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return steps.size();
      },
      10000, 30s));
  std::this_thread::sleep_for(200ms);
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(steps.size(), 10000u);
  std::vector<int> seen(10000, 0);
  for (auto s : steps) {
    ASSERT_LT(s, 10000u);
    ++seen[s];
  }
  for (uint32_t i = 0; i < 10000; ++i) ASSERT_EQ(seen[i], 1) << "step " << i;
  for (uint32_t i = 0; i < 10000; ++i) ASSERT_EQ(steps[i], i) << "out of order at " << i;
}

TEST(MultiProcess, LateJoinerGetsTheLastLatchedSampleAndPeerStopsCleanlyOnSigterm) {
  const int domain = qavatar_msgs::testing::private_domain();
  qavatar_msgs::testing::Child peer(kPeer, {"-p", "mode:=latched", "-p", "count:=3"}, domain);
  ASSERT_EQ(peer.read_line(), "ready");  // published before this process subscribed
  qm::Node node("late_joiner", {domain, ""});
  std::mutex mutex;
  std::vector<uint64_t> versions;
  auto sub = node.create_subscription<qm::msg::PolicyWeights>(
      "/test/policy", qm::Qos::latched(), [&](const qm::msg::PolicyWeights& w) {
        std::lock_guard<std::mutex> lock(mutex);
        versions.push_back(w.version());
      });
  ASSERT_TRUE(qm::detail::wait_until_count(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return versions.size();
      },
      1, 20s));
  std::this_thread::sleep_for(300ms);
  {
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_EQ(versions.size(), 1u);  // keep last 1: only the newest
    EXPECT_EQ(versions[0], 3u);
  }
  peer.signal(SIGTERM);
  EXPECT_EQ(peer.wait(10s), 0);
}

TEST(MultiProcess, SigintAlsoStopsCleanly) {
  qavatar_msgs::testing::Child peer(kPeer, {"-p", "mode:=latched", "-p", "count:=1"},
                                    qavatar_msgs::testing::private_domain());
  ASSERT_EQ(peer.read_line(), "ready");
  peer.signal(SIGINT);
  EXPECT_EQ(peer.wait(10s), 0);
}

// Bad configuration: exit 2, one line on stderr naming the problem, no hang.
int exit_code_of(const std::vector<std::string>& args) {
  qavatar_msgs::testing::Child peer(kPeer, args, qavatar_msgs::testing::private_domain());
  return peer.wait(20s);
}

TEST(MultiProcess, BadConfigurationExitsWithCode2) {
  EXPECT_EQ(exit_code_of({"--params-file", kData + "/malformed.yaml"}), 2);
  EXPECT_EQ(exit_code_of({"--params-file", "/nonexistent.yaml"}), 2);
  EXPECT_EQ(exit_code_of({"-p", "mode:=sideways"}), 2);
  EXPECT_EQ(exit_code_of({"--bogus"}), 2);
  EXPECT_EQ(exit_code_of({"-p", "qos_profiles_file:=/nonexistent.xml"}), 2);
  EXPECT_EQ(exit_code_of({"-p", "qos:=no_such_preset"}), 2);
  EXPECT_EQ(exit_code_of({"-p", "qos_profiles_file:=" + kData + "/profiles.xml", "-p",
                          "qos:=profile:no_such_profile"}),
            2);
  EXPECT_EQ(exit_code_of({"--help"}), 0);
}

TEST(MultiProcess, DdsEntityThatCannotBeCreatedExitsWithCode1) {
  EXPECT_EQ(exit_code_of({"-p", "qos_profiles_file:=" + kData + "/profiles.xml", "-p",
                          "qos:=profile:test_inconsistent_writer"}),
            1);
}

TEST(MultiProcess, BadDomainIdExitsWithCode2) {
  qavatar_msgs::testing::Child peer(kPeer, {}, 233);  // ROS_DOMAIN_ID=233: out of range
  EXPECT_EQ(peer.wait(20s), 2);
}

}  // namespace
