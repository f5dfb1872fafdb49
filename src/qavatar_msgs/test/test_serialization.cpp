// CDR round trip of every message type: typical, empty and 1e5-element sequences.
#include <gtest/gtest.h>

#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/serialization.hpp"

namespace qm = qavatar_msgs;
using namespace qavatar_msgs::msg;

namespace {

std::vector<float> ramp_f(size_t n, float scale) {
  std::vector<float> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = scale * static_cast<float>(i) - 0.5f;
  return v;
}
std::vector<double> ramp_d(size_t n, double scale) {
  std::vector<double> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = scale * static_cast<double>(i) + 0.25;
  return v;
}
Time stamp() {
  Time t;
  t.sec(1702550000);
  t.nanosec(123456789);
  return t;
}

// Builds a message whose every sequence holds n elements (n = 0: empty).
template <typename T>
T make(size_t n);

template <>
Time make<Time>(size_t) {
  return stamp();
}

template <>
RobotState make<RobotState>(size_t n) {
  RobotState m;
  m.stamp(stamp());
  m.robot("ur5e");
  std::vector<std::string> names;
  for (size_t i = 0; i < n; ++i) names.push_back("joint_" + std::to_string(i));
  m.joint_names(names);
  m.position(ramp_d(n, 0.1));
  m.velocity(ramp_d(n, -0.2));
  m.effort(ramp_d(n, 3.0));
  m.eef_position({0.1, -0.2, 1.3});
  m.eef_orientation({1.0, 0.0, 0.0, 0.0});
  m.gripper(ramp_d(n, 0.01));
  return m;
}

template <>
Observation make<Observation>(size_t n) {
  Observation m;
  m.stamp(stamp());
  m.env_id(3);
  m.episode(17);
  m.step(999);
  m.values(ramp_f(n, 0.5f));
  return m;
}

template <>
Action make<Action>(size_t n) {
  Action m;
  m.stamp(stamp());
  m.env_id(1);
  m.episode(2);
  m.step(3);
  m.values(ramp_f(n, -0.001f));
  m.policy_version(42);
  return m;
}

template <>
Transition make<Transition>(size_t n) {
  Transition m;
  m.stamp(stamp());
  m.env_id(7);
  m.episode(8);
  m.step(9);
  m.obs(ramp_f(n, 1.0f));
  m.action(ramp_f(n, 0.25f));
  m.reward(-10.5f);
  m.next_obs(ramp_f(n, 2.0f));
  m.terminated(true);
  m.truncated(false);
  return m;
}

template <>
EpisodeSummary make<EpisodeSummary>(size_t) {
  EpisodeSummary m;
  m.stamp(stamp());
  m.env_id(4);
  m.episode(5);
  m.episode_return(216.6);
  m.length(1000);
  m.success(true);
  return m;
}

template <>
PolicyWeights make<PolicyWeights>(size_t n) {
  PolicyWeights m;
  m.stamp(stamp());
  m.version(123456789012ull);
  m.architecture("tanh_gaussian_mlp_relu");
  std::vector<uint32_t> sizes(n);
  for (size_t i = 0; i < n; ++i) sizes[i] = static_cast<uint32_t>(i);
  m.layer_sizes(sizes);
  m.values(ramp_f(n, 1e-3f));
  return m;
}

template <>
TrainingStatus make<TrainingStatus>(size_t) {
  TrainingStatus m;
  m.stamp(stamp());
  m.env_steps(100000);
  m.received(100010);
  m.updates(99900);
  m.skipped_updates(2);
  m.alpha(0.37);
  m.eps_td(1.5);
  m.eps_cd(2.5);
  m.actor_loss(-3.0);
  m.critic_loss(0.1);
  m.mapping_loss(0.2);
  m.entropy_coef(0.05);
  m.env_steps_per_s(120.0);
  m.updates_per_s(119.0);
  m.sims_live(1);
  m.sims_lost({"ur5e_b"});
  return m;
}

template <typename T>
class CdrRoundTrip : public ::testing::Test {};

using AllMessages = ::testing::Types<Time, RobotState, Observation, Action, Transition,
                                     EpisodeSummary, PolicyWeights, TrainingStatus>;
TYPED_TEST_SUITE(CdrRoundTrip, AllMessages);

TYPED_TEST(CdrRoundTrip, TypicalMessageSurvives) {
  const TypeParam in = make<TypeParam>(51);
  EXPECT_EQ(qm::deserialize<TypeParam>(qm::serialize(in)), in);
}

TYPED_TEST(CdrRoundTrip, EmptySequencesSurvive) {
  const TypeParam in = make<TypeParam>(0);
  EXPECT_EQ(qm::deserialize<TypeParam>(qm::serialize(in)), in);
}

TYPED_TEST(CdrRoundTrip, HundredThousandElementSequencesSurvive) {
  const TypeParam in = make<TypeParam>(100000);
  const auto bytes = qm::serialize(in);
  EXPECT_EQ(qm::deserialize<TypeParam>(bytes), in);
}

TEST(CdrRoundTrip, LargeSequenceReallyIsLarge) {
  // Guards the test above against a make() that ignores n.
  const auto bytes = qm::serialize(make<Transition>(100000));
  EXPECT_GT(bytes.size(), 3u * 100000u * sizeof(float));
}

TEST(CdrRoundTrip, TruncatedBytesAreRejected) {
  auto bytes = qm::serialize(make<Observation>(100));
  bytes.resize(bytes.size() / 2);
  EXPECT_THROW(qm::deserialize<Observation>(bytes), std::exception);
}

TEST(TypeNames, FollowRos2Convention) {
  EXPECT_STREQ(qm::TypeSupportOf<Observation>::kName, "qavatar_msgs::msg::dds_::Observation_");
  ObservationPubSubType type;
  EXPECT_EQ(std::string(type.getName()), qm::TypeSupportOf<Observation>::kName);
}

}  // namespace
