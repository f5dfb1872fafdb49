// A user's Fast DDS profiles file named by FASTRTPS_DEFAULT_PROFILES_FILE (set by this test's
// ctest entry to test/data/override_qos.xml) replaces the shipped one, as in ROS 2: its
// profile of a preset wins, and a preset it lacks keeps the values in code.
#include <gtest/gtest.h>

#include <cstdlib>

#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/testing/child_process.hpp"

namespace qm = qavatar_msgs;

TEST(XmlOverride, TheUsersFileReplacesTheShippedProfiles) {
  const char* file = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  ASSERT_NE(file, nullptr) << "run by ctest, which sets FASTRTPS_DEFAULT_PROFILES_FILE";
  qm::Node node("n", {qm::testing::private_domain()});
  const qm::EffectiveQos reliable = node.effective_writer_qos(qm::Qos::reliable());
  EXPECT_EQ(reliable.source, "profile qavatar_reliable");
  EXPECT_EQ(reliable.depth, 3);  // the user's value, not the shipped 10
  const qm::EffectiveQos reader = node.effective_reader_qos(qm::Qos::reliable());
  EXPECT_EQ(reader.depth, 3);
  // Not in the user's file: the preset's own values.
  const qm::EffectiveQos latched = node.effective_writer_qos(qm::Qos::latched());
  EXPECT_EQ(latched.source, "code");
  EXPECT_TRUE(latched.transient_local);
  EXPECT_EQ(latched.depth, 1);
}
