// In-process publish/subscribe over the runtime, and domain isolation.
#include <gtest/gtest.h>

#include <mutex>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/testing/child_process.hpp"

namespace qm = qavatar_msgs;
using qavatar_msgs::msg::Transition;
using namespace std::chrono_literals;

namespace {

struct Received {
  std::mutex mutex;
  std::vector<uint32_t> steps;
  void add(const Transition& t) {
    std::lock_guard<std::mutex> lock(mutex);
    steps.push_back(t.step());
  }
  size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return steps.size();
  }
};

Transition transition(uint32_t step) {
  Transition t;
  t.step(step);
  t.obs(std::vector<float>(51, 0.5f));
  t.action(std::vector<float>(7, -0.25f));
  t.next_obs(std::vector<float>(51, 0.75f));
  t.reward(static_cast<float>(step));
  return t;
}

TEST(PubSub, TenThousandReliableMessagesAllArriveInOrder) {
  const int domain = qavatar_msgs::testing::private_domain();
  qm::Node sender("sender", {domain, ""});
  qm::Node receiver("receiver", {domain, ""});
  Received got;
  auto sub = receiver.create_subscription<Transition>(
      "/test/transition", qm::Qos::reliable_keep_all(), [&](const Transition& t) { got.add(t); });
  auto pub = sender.create_publisher<Transition>("/test/transition", qm::Qos::reliable_keep_all());
  ASSERT_TRUE(pub->wait_for_matched(1, 10s));
  ASSERT_TRUE(sub->wait_for_matched(1, 10s));

  constexpr uint32_t kCount = 10000;
  uint64_t retries = 0;
  for (uint32_t i = 0; i < kCount; ++i) {
    while (!pub->publish(transition(i))) ++retries;  // full history: back-pressure, retry
  }
  ASSERT_TRUE(qm::detail::wait_until_count([&] { return got.size(); }, kCount, 60s))
      << "received " << got.size() << " of " << kCount << " (retries " << retries << ")";
  std::this_thread::sleep_for(200ms);  // would catch duplicates arriving late
  ASSERT_EQ(got.size(), kCount);
  for (uint32_t i = 0; i < kCount; ++i) ASSERT_EQ(got.steps[i], i) << "at index " << i;
  EXPECT_EQ(sub->received(), kCount);
}

TEST(PubSub, OnePublisherAndSubscriberInTheSameNode) {
  qm::Node node("loopback", {qavatar_msgs::testing::private_domain(), ""});
  Received got;
  auto sub = node.create_subscription<Transition>("/test/self", qm::Qos::reliable(),
                                                  [&](const Transition& t) { got.add(t); });
  auto pub = node.create_publisher<Transition>("/test/self", qm::Qos::reliable());
  ASSERT_TRUE(pub->wait_for_matched(1, 10s));
  ASSERT_TRUE(sub->wait_for_matched(1, 10s));
  ASSERT_TRUE(pub->publish(transition(5)));
  ASSERT_TRUE(qm::detail::wait_until_count([&] { return got.size(); }, 1, 10s));
  EXPECT_EQ(got.steps.at(0), 5u);
}

TEST(PubSub, ThrowingCallbackIsCountedAndTheNodeKeepsReceiving) {
  qm::Node node("thrower", {qavatar_msgs::testing::private_domain(), ""});
  Received got;
  auto sub = node.create_subscription<Transition>("/test/bad", qm::Qos::reliable(),
                                                  [&](const Transition& t) {
                                                    if (t.step() % 2 == 1)
                                                      throw std::runtime_error("odd");
                                                    got.add(t);
                                                  });
  auto pub = node.create_publisher<Transition>("/test/bad", qm::Qos::reliable());
  ASSERT_TRUE(pub->wait_for_matched(1, 10s));
  ASSERT_TRUE(sub->wait_for_matched(1, 10s));
  for (uint32_t i = 0; i < 10; ++i) ASSERT_TRUE(pub->publish(transition(i)));
  ASSERT_TRUE(qm::detail::wait_until_count([&] { return got.size(); }, 5, 10s));
  EXPECT_EQ(sub->callback_errors(), 5u);
  EXPECT_EQ(sub->received(), 10u);
}

TEST(Domains, ParticipantsOnDifferentDomainsDoNotSeeEachOther) {
  const int a = qavatar_msgs::testing::private_domain();
  const int b = a + 1;
  qm::Node on_a("node_a", {a, ""});
  qm::Node on_b("node_b", {b, ""});
  qm::Node also_a("node_a2", {a, ""});
  Received got_b, got_a;
  const auto qos = qm::Qos::reliable_keep_all();
  auto sub_b = on_b.create_subscription<Transition>("/test/isolated", qos,
                                                    [&](const Transition& t) { got_b.add(t); });
  auto sub_a = also_a.create_subscription<Transition>("/test/isolated", qos,
                                                      [&](const Transition& t) { got_a.add(t); });
  auto pub = on_a.create_publisher<Transition>("/test/isolated", qos);
  // The same-domain subscriber is the control: it must match and receive.
  ASSERT_TRUE(pub->wait_for_matched(1, 10s));
  ASSERT_TRUE(sub_a->wait_for_matched(1, 10s));
  for (uint32_t i = 0; i < 20; ++i) ASSERT_TRUE(pub->publish(transition(i)));
  ASSERT_TRUE(qm::detail::wait_until_count([&] { return got_a.size(); }, 20, 10s));
  std::this_thread::sleep_for(1s);  // discovery across domains would have happened by now
  EXPECT_EQ(pub->matched(), 1u);
  EXPECT_EQ(sub_b->matched(), 0u);
  EXPECT_EQ(got_b.size(), 0u);
}

TEST(Domains, RosDomainIdIsValidated) {
  ::setenv("ROS_DOMAIN_ID", "17", 1);
  EXPECT_EQ(qm::domain_id_from_environment(), 17);
  ::setenv("ROS_DOMAIN_ID", "300", 1);
  EXPECT_THROW(qm::domain_id_from_environment(), qm::ConfigError);
  ::setenv("ROS_DOMAIN_ID", "seven", 1);
  EXPECT_THROW(qm::domain_id_from_environment(), qm::ConfigError);
  ::unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(qm::domain_id_from_environment(), 0);
}

}  // namespace

namespace {

// QAVATAR_DDS_CALL_TIMEOUT_S sets the DDS call watchdog of nodes that leave it to the
// environment; a value that is not seconds is a configuration error naming it.
TEST(PubSub, TheCallWatchdogTimeoutFromTheEnvironmentIsChecked) {
  const int domain = qm::testing::private_domain();
  setenv("QAVATAR_DDS_CALL_TIMEOUT_S", "ten", 1);
  try {
    qm::Node n("watchdog_env", qm::NodeOptions{domain});
    ADD_FAILURE() << "QAVATAR_DDS_CALL_TIMEOUT_S=ten was accepted";
  } catch (const qm::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("QAVATAR_DDS_CALL_TIMEOUT_S 'ten'"), std::string::npos);
  }
  setenv("QAVATAR_DDS_CALL_TIMEOUT_S", "1.5", 1);
  EXPECT_NO_THROW(qm::Node("watchdog_env", qm::NodeOptions{domain}));
  qm::NodeOptions explicit_zero{domain};
  explicit_zero.dds_call_timeout_s = 0;  // set in code: the environment is not read
  setenv("QAVATAR_DDS_CALL_TIMEOUT_S", "ten", 1);
  EXPECT_NO_THROW(qm::Node("watchdog_env", explicit_zero));
  unsetenv("QAVATAR_DDS_CALL_TIMEOUT_S");
}

}  // namespace
