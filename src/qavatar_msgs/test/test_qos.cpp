// QoS presets, XML profiles, topic-name mapping and the errors for each.
#include <gtest/gtest.h>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/testing/child_process.hpp"

namespace qm = qavatar_msgs;
using qavatar_msgs::msg::Observation;
using namespace std::chrono_literals;

namespace {

const std::string kData = QAVATAR_TEST_DATA;

TEST(Qos, PresetsMatchTheirRos2Namesakes) {
  const auto sensor = qm::Qos::from_name("sensor_data");
  EXPECT_EQ(sensor.reliability, qm::Qos::Reliability::kBestEffort);
  EXPECT_EQ(sensor.depth, 5);
  const auto latched = qm::Qos::from_name("latched");
  EXPECT_EQ(latched.durability, qm::Qos::Durability::kTransientLocal);
  EXPECT_EQ(latched.reliability, qm::Qos::Reliability::kReliable);
  EXPECT_EQ(latched.depth, 1);
  EXPECT_EQ(qm::Qos::from_name("reliable_keep_all").history, qm::Qos::History::kKeepAll);
  EXPECT_EQ(qm::Qos::from_name("profile:my_writer").xml_profile, "my_writer");
}

TEST(Qos, UnknownPresetNameIsAConfigErrorListingTheKnownOnes) {
  try {
    qm::Qos::from_name("best_effort_please");
    FAIL() << "no error";
  } catch (const qm::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'best_effort_please'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("sensor_data"), std::string::npos) << msg;
  }
}

TEST(TopicNames, RosNamesGetTheRtPrefix) {
  EXPECT_EQ(qm::dds_topic_name("/ur5e/observation"), "rt/ur5e/observation");
  EXPECT_EQ(qm::dds_topic_name("/qavatar/policy"), "rt/qavatar/policy");
}

TEST(TopicNames, InvalidNamesAreRejected) {
  for (const char* bad : {"", "ur5e/obs", "/ur5e//obs", "/ur5e/", "/ur5e/obs-1", "/1robot"}) {
    EXPECT_THROW(qm::dds_topic_name(bad), qm::ConfigError) << bad;
  }
}

// The shipped dds/qavatar_qos.xml (installed, loaded by every node) holds each preset's values:
// a node's endpoints get them from the file, and they are the values in code.
TEST(XmlProfiles, ShippedProfilesHoldThePresetsValuesAndNodesUseThem) {
  qm::Node node("n", {qavatar_msgs::testing::private_domain()});
  for (const std::string& name : qm::Qos::preset_names()) {
    const qm::Qos preset = qm::Qos::from_name(name);
    for (const qm::EffectiveQos& e :
         {node.effective_writer_qos(preset), node.effective_reader_qos(preset)}) {
      EXPECT_EQ(e.source, "profile qavatar_" + name);
      EXPECT_EQ(e.reliable, preset.reliability == qm::Qos::Reliability::kReliable) << name;
      EXPECT_EQ(e.transient_local, preset.durability == qm::Qos::Durability::kTransientLocal)
          << name;
      EXPECT_EQ(e.keep_all, preset.history == qm::Qos::History::kKeepAll) << name;
      EXPECT_EQ(e.depth, preset.history == qm::Qos::History::kKeepAll ? 0 : preset.depth) << name;
      EXPECT_DOUBLE_EQ(e.max_blocking_time_s, preset.max_blocking_time_s) << name;
    }
  }
  // A QoS of one's own (another depth) is not a preset: its fields, not a profile.
  const qm::EffectiveQos own = node.effective_writer_qos(qm::Qos::reliable(100));
  EXPECT_EQ(own.source, "code");
  EXPECT_EQ(own.depth, 100);
}

TEST(XmlProfiles, MissingProfilesFileIsAConfigError) {
  EXPECT_THROW(
      qm::Node("n", {qavatar_msgs::testing::private_domain(), "/nonexistent/profiles.xml"}),
      qm::ConfigError);
}

TEST(XmlProfiles, UnknownProfileNameIsAConfigError) {
  qm::Node node("n", {qavatar_msgs::testing::private_domain(), kData + "/profiles.xml"});
  try {
    node.create_publisher<Observation>("/test/obs", qm::Qos::from_name("profile:no_such"));
    FAIL() << "no error";
  } catch (const qm::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'no_such'"), std::string::npos) << e.what();
  }
}

TEST(XmlProfiles, NamedProfilesCarryMessages) {
  qm::Node node("n", {qavatar_msgs::testing::private_domain(), kData + "/profiles.xml"});
  std::atomic<int> got{0};
  auto sub = node.create_subscription<Observation>(
      "/test/profiled", qm::Qos::from_name("profile:test_keep_all_reader"),
      [&](const Observation&) { ++got; });
  auto pub = node.create_publisher<Observation>("/test/profiled",
                                                qm::Qos::from_name("profile:test_keep_all_writer"));
  ASSERT_TRUE(pub->wait_for_matched(1, 10s));
  ASSERT_TRUE(sub->wait_for_matched(1, 10s));
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(pub->publish(Observation()));
  EXPECT_TRUE(
      qm::detail::wait_until_count([&] { return static_cast<size_t>(got.load()); }, 100, 10s));
}

TEST(XmlProfiles, WriterDdsRefusesIsARuntimeErrorNotAConfigError) {
  qm::Node node("n", {qavatar_msgs::testing::private_domain(), kData + "/profiles.xml"});
  try {
    node.create_publisher<Observation>("/test/bad_qos",
                                       qm::Qos::from_name("profile:test_inconsistent_writer"));
    FAIL() << "no error";
  } catch (const qm::ConfigError& e) {
    FAIL() << "expected a runtime failure, got a ConfigError: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create a DataWriter on /test/bad_qos"),
              std::string::npos)
        << e.what();
  }
}

TEST(Topics, OneTopicNameCannotCarryTwoTypes) {
  qm::Node node("n", {qavatar_msgs::testing::private_domain(), ""});
  auto pub = node.create_publisher<Observation>("/test/typed", qm::Qos::reliable());
  EXPECT_THROW(node.create_publisher<qm::msg::Action>("/test/typed", qm::Qos::reliable()),
               qm::ConfigError);
}

}  // namespace
