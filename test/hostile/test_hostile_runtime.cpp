// Every message type's subscription against the hostile client, in one process: payloads that
// are not valid CDR (invalid encapsulation header, too short, truncated, trailing bytes) and
// writers announcing no layout hash or another one are rejected and counted per class; the
// subscription goes on accepting valid samples.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "hostile_client.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/serialization.hpp"
#include "qavatar_msgs/testing/child_process.hpp"

namespace qm = qavatar_msgs;
namespace qst = qavatar_system_tests;
using namespace std::chrono_literals;

namespace {

bool eventually(const std::function<bool()>& ok, std::chrono::duration<double> timeout = 10s) {
  return qst::eventually(ok, timeout);
}

template <typename T>
class HostileRuntime : public ::testing::Test {};

using AllTypes = ::testing::Types<qm::msg::Time, qm::msg::RobotState, qm::msg::Observation,
                                  qm::msg::Action, qm::msg::Transition, qm::msg::EpisodeSummary,
                                  qm::msg::PolicyWeights, qm::msg::TrainingStatus>;
TYPED_TEST_SUITE(HostileRuntime, AllTypes);

}  // namespace

TYPED_TEST(HostileRuntime, MalformedPayloadsAndForeignLayoutsAreCountedAndValidOnesStillArrive) {
  using T = TypeParam;
  const int domain = qm::testing::private_domain(7);
  qm::Node node("victim", {domain});
  std::atomic<int> delivered{0};
  auto sub = node.create_subscription<T>("/hostile/topic", qm::Qos::reliable(100),
                                         [&](const T&) { ++delivered; });
  qst::HostileParticipant hostile(domain);
  const std::string type_name = qm::TypeSupportOf<T>::kName;
  qst::EndpointOptions ours;
  ours.user_data = qm::type_hash_user_data(qm::TypeSupportOf<T>::kTypeHash);
  auto liar = hostile.raw_writer("rt/hostile/topic", type_name, ours);  // our hash, any bytes
  ASSERT_TRUE(liar->wait_for_matched(1, 20));
  ASSERT_TRUE(eventually([&] { return sub->matched() >= 1; }));

  const std::vector<uint8_t> valid = qm::serialize(T());
  std::vector<uint8_t> trailing = valid;
  trailing.insert(trailing.end(), {1, 2, 3, 4, 5, 6, 7, 8});
  const std::vector<std::vector<uint8_t>> bad = {
      {0xde, 0xad, 0xbe, 0xef, 1, 2, 3, 4},                   // invalid encapsulation header
      {0x00, 0x01},                                           // shorter than the header
      std::vector<uint8_t>(valid.begin(), valid.end() - 1),   // truncated
      trailing,                                               // a longer layout
      {0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0x7f, 0, 0}  // huge length, little data
  };
  for (const auto& b : bad) ASSERT_TRUE(liar->send(b));
  ASSERT_TRUE(liar->send(valid));
  // Decoding never throws, so the process is still here; every bad payload was counted.
  ASSERT_TRUE(eventually([&] { return delivered.load() == 1; }));
  // Time's last sample is only 8 bytes: "truncated" and "huge length" both end inside it.
  EXPECT_TRUE(eventually([&] { return sub->stats().decode_failures == bad.size(); }))
      << sub->stats().decode_failures;

  // Writers with no layout hash, or another one: their samples are not decoded at all.
  qst::EndpointOptions other;
  other.user_data = qm::type_hash_user_data("00000000000000000000000000000000");
  auto no_hash = hostile.raw_writer("rt/hostile/topic", type_name);
  auto wrong_hash = hostile.raw_writer("rt/hostile/topic2", type_name, other);
  auto sub2 = node.create_subscription<T>("/hostile/topic2", qm::Qos::reliable(100),
                                          [&](const T&) { ++delivered; });
  ASSERT_TRUE(no_hash->wait_for_matched(1, 20));
  ASSERT_TRUE(wrong_hash->wait_for_matched(1, 20));
  ASSERT_TRUE(no_hash->send(valid));
  ASSERT_TRUE(wrong_hash->send(valid));
  EXPECT_TRUE(eventually([&] { return sub->stats().type_mismatches == 1; }));
  EXPECT_TRUE(eventually([&] { return sub2->stats().type_mismatches == 1; }));
  EXPECT_EQ(delivered.load(), 1);
  EXPECT_EQ(sub->stats().received, 1u);
}

TEST(HostileRuntime, OurOwnWritersInAnotherProcessAnnounceTheHashAndAreAccepted) {
  // Two nodes of our runtime in one process are two participants: discovery, not a shortcut,
  // decides, so this pins that honest writers pass the layout check from the first sample.
  const int domain = qm::testing::private_domain(8);
  qm::Node a("a", {domain}), b("b", {domain});
  std::atomic<int> got{0};
  auto sub = b.create_subscription<qm::msg::Action>("/x/action", qm::Qos::reliable(100),
                                                    [&](const qm::msg::Action&) { ++got; });
  auto pub = a.create_publisher<qm::msg::Action>("/x/action", qm::Qos::reliable(100));
  ASSERT_TRUE(pub->wait_for_matched(1, 20s));
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(pub->publish(qm::msg::Action()));
  EXPECT_TRUE(eventually([&] { return got.load() == 50; }));
  EXPECT_EQ(sub->stats().type_mismatches, 0u);
  EXPECT_EQ(sub->stats().decode_failures, 0u);
}
