// CDR bytes of the ROS 2 types (msg/ros2/) against byte arrays written by hand from ROS 2's
// message definitions and the CDR rules (XCDR1, as rmw_fastrtps sends): a 4-byte encapsulation
// header (00 01 00 00: CDR little endian), then every primitive aligned to its size counted
// from the end of the header (doubles to 8), strings as a uint32 length that includes the
// terminating NUL, then the characters and the NUL, sequences as a uint32 element count, then
// the elements. If these pass, a ROS 2 node on Fast DDS reads what we write and we read what
// it writes.
#include <gtest/gtest.h>

#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/serialization.hpp"

namespace qm = qavatar_msgs;

namespace {

using Bytes = std::vector<uint8_t>;

TEST(Ros2Types, DdsTypeNamesAreRos2s) {
  EXPECT_STREQ(qm::TypeSupportOf<sensor_msgs::msg::JointState>::kName,
               "sensor_msgs::msg::dds_::JointState_");
  EXPECT_STREQ(qm::TypeSupportOf<std_msgs::msg::Float64MultiArray>::kName,
               "std_msgs::msg::dds_::Float64MultiArray_");
  EXPECT_STREQ(qm::TypeSupportOf<std_msgs::msg::Header>::kName, "std_msgs::msg::dds_::Header_");
  EXPECT_STREQ(qm::TypeSupportOf<builtin_interfaces::msg::Time>::kName,
               "builtin_interfaces::msg::dds_::Time_");
  EXPECT_TRUE(qm::TypeSupportOf<sensor_msgs::msg::JointState>::kForeign);
  EXPECT_TRUE(qm::TypeSupportOf<std_msgs::msg::Float64MultiArray>::kForeign);
  EXPECT_FALSE(qm::TypeSupportOf<qm::msg::RobotState>::kForeign);
}

// JointState{header{stamp{1, 2}, "base"}, name ["j1", "j2"], position [1.0], velocity [],
// effort [-2.5]}.
TEST(Ros2Types, JointStateBytesMatchTheHandBuiltCdr) {
  const Bytes expected = {
      0x00, 0x01, 0x00, 0x00,                          // encapsulation: CDR_LE, options 0
      0x01, 0x00, 0x00, 0x00,                          // 0: header.stamp.sec = 1
      0x02, 0x00, 0x00, 0x00,                          // 4: header.stamp.nanosec = 2
      0x05, 0x00, 0x00, 0x00,                          // 8: frame_id length 5 ("base" + NUL)
      'b',  'a',  's',  'e',  0x00,                    // 12..16
      0x00, 0x00, 0x00,                                // 17: pad to 4
      0x02, 0x00, 0x00, 0x00,                          // 20: name: 2 strings
      0x03, 0x00, 0x00, 0x00, 'j',  '1',  0x00,        // 24: "j1" (length 3), ends at 31
      0x00,                                            // 31: pad to 4
      0x03, 0x00, 0x00, 0x00, 'j',  '2',  0x00,        // 32: "j2", ends at 39
      0x00,                                            // 39: pad to 4
      0x01, 0x00, 0x00, 0x00,                          // 40: position: 1 double
      0x00, 0x00, 0x00, 0x00,                          // 44: pad to 8
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F,  // 48: 1.0
      0x00, 0x00, 0x00, 0x00,                          // 56: velocity: empty
      0x01, 0x00, 0x00, 0x00,                          // 60: effort: 1 double (already at 8)
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x04, 0xC0,  // 64: -2.5
  };
  sensor_msgs::msg::JointState m;
  m.header().stamp().sec(1);
  m.header().stamp().nanosec(2);
  m.header().frame_id("base");
  m.name({"j1", "j2"});
  m.position({1.0});
  m.effort({-2.5});
  EXPECT_EQ(qm::serialize(m), expected);

  const auto back = qm::deserialize<sensor_msgs::msg::JointState>(expected);
  EXPECT_EQ(back.header().stamp().sec(), 1);
  EXPECT_EQ(back.header().stamp().nanosec(), 2u);
  EXPECT_EQ(back.header().frame_id(), "base");
  EXPECT_EQ(back.name(), (std::vector<std::string>{"j1", "j2"}));
  EXPECT_EQ(back.position(), std::vector<double>{1.0});
  EXPECT_TRUE(back.velocity().empty());
  EXPECT_EQ(back.effort(), std::vector<double>{-2.5});
}

// Float64MultiArray{layout{dim [{"x", 6, 6}], data_offset 0}, data [0.5, -0.25]}.
TEST(Ros2Types, Float64MultiArrayBytesMatchTheHandBuiltCdr) {
  const Bytes expected = {
      0x00, 0x01, 0x00, 0x00,                          // encapsulation: CDR_LE, options 0
      0x01, 0x00, 0x00, 0x00,                          // 0: layout.dim: 1 dimension
      0x02, 0x00, 0x00, 0x00, 'x',  0x00,              // 4: label "x" (length 2), ends at 10
      0x00, 0x00,                                      // 10: pad to 4
      0x06, 0x00, 0x00, 0x00,                          // 12: size 6
      0x06, 0x00, 0x00, 0x00,                          // 16: stride 6
      0x00, 0x00, 0x00, 0x00,                          // 20: layout.data_offset 0
      0x02, 0x00, 0x00, 0x00,                          // 24: data: 2 doubles
      0x00, 0x00, 0x00, 0x00,                          // 28: pad to 8
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // 32: 0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xD0, 0xBF,  // 40: -0.25
  };
  std_msgs::msg::Float64MultiArray m;
  std_msgs::msg::MultiArrayDimension d;
  d.label("x");
  d.size(6);
  d.stride(6);
  m.layout().dim({d});
  m.layout().data_offset(0);
  m.data({0.5, -0.25});
  EXPECT_EQ(qm::serialize(m), expected);

  const auto back = qm::deserialize<std_msgs::msg::Float64MultiArray>(expected);
  ASSERT_EQ(back.layout().dim().size(), 1u);
  EXPECT_EQ(back.layout().dim()[0].label(), "x");
  EXPECT_EQ(back.layout().dim()[0].size(), 6u);
  EXPECT_EQ(back.layout().dim()[0].stride(), 6u);
  EXPECT_EQ(back.layout().data_offset(), 0u);
  EXPECT_EQ(back.data(), (std::vector<double>{0.5, -0.25}));
}

// What `ros2 topic pub /forward_velocity_controller/commands std_msgs/msg/Float64MultiArray
// "{data: [0.1]}"` sends: an empty layout.
TEST(Ros2Types, Float64MultiArrayWithAnEmptyLayout) {
  const Bytes expected = {
      0x00, 0x01, 0x00, 0x00,                          // encapsulation
      0x00, 0x00, 0x00, 0x00,                          // 0: layout.dim: empty
      0x00, 0x00, 0x00, 0x00,                          // 4: data_offset 0
      0x01, 0x00, 0x00, 0x00,                          // 8: data: 1 double
      0x00, 0x00, 0x00, 0x00,                          // 12: pad to 8
      0x9A, 0x99, 0x99, 0x99, 0x99, 0x99, 0xB9, 0x3F,  // 16: 0.1
  };
  std_msgs::msg::Float64MultiArray m;
  m.data({0.1});
  EXPECT_EQ(qm::serialize(m), expected);
  EXPECT_EQ(qm::deserialize<std_msgs::msg::Float64MultiArray>(expected).data(),
            std::vector<double>{0.1});
}

// An empty JointState (the frame_id still carries its NUL). A writer may pad a payload with up
// to 3 zero bytes (RTPS alignment); the decoder accepts them.
TEST(Ros2Types, EmptyJointStateAndPadding) {
  Bytes bytes = {
      0x00, 0x01, 0x00, 0x00,  // encapsulation
      0x00, 0x00, 0x00, 0x00,  // 0: stamp.sec 0
      0x00, 0x00, 0x00, 0x00,  // 4: stamp.nanosec 0
      0x01, 0x00, 0x00, 0x00,  // 8: frame_id "" (length 1: the NUL)
      0x00, 0x00, 0x00, 0x00,  // 12: the NUL, then pad to 4
      0x00, 0x00, 0x00, 0x00,  // 16: name: empty
      0x00, 0x00, 0x00, 0x00,  // 20: position: empty
      0x00, 0x00, 0x00, 0x00,  // 24: velocity: empty
      0x00, 0x00, 0x00, 0x00,  // 28: effort: empty
  };
  EXPECT_EQ(qm::serialize(sensor_msgs::msg::JointState()), bytes);
  bytes.push_back(0x00);
  EXPECT_NO_THROW(qm::deserialize<sensor_msgs::msg::JointState>(bytes));
}

}  // namespace
