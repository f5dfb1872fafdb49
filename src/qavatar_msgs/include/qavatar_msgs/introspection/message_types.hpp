#pragma once

// Every message type the introspection verbs can echo, by DDS type name: how to print it and
// how to subscribe to it with our typed subscription (so the reader announces our layout hash).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "qavatar_msgs/introspection/field_writer.hpp"
#include "qavatar_msgs/node.hpp"

namespace qavatar_msgs::introspection {

// One received sample, printable on demand (hz never prints, echo prints each).
class Sample {
 public:
  virtual ~Sample() = default;
  virtual void print(std::ostream& out, const PrintOptions& options) const = 0;
};

using SampleCallback = std::function<void(const Sample&)>;

// A typed Subscription<T> behind a type-independent handle.
class AnySubscription {
 public:
  virtual ~AnySubscription() = default;
  virtual size_t matched() const = 0;
  virtual ReaderStats stats() const = 0;
};

struct MessageType {
  std::string dds_name;   // "qavatar_msgs::msg::dds_::Observation_"
  std::string ros_name;   // "qavatar_msgs/msg/Observation"
  std::string type_hash;  // the layout hash this build announces
  // `on_sample` runs on a DDS listener thread, once per valid sample.
  std::function<std::unique_ptr<AnySubscription>(Node&, const std::string& topic, const Qos&,
                                                 SampleCallback on_sample)>
      subscribe;
  // Prints a serialized sample (as on the wire); anything but kOk prints nothing.
  std::function<DecodeStatus(const std::vector<uint8_t>& payload, std::ostream&,
                             const PrintOptions&)>
      print_payload;
  // A default-constructed sample, serialized (every field present, sequences empty).
  std::function<std::vector<uint8_t>()> default_payload;
};

// The table of every type (src/introspection/message_types.cpp), sorted by name.
const std::vector<MessageType>& message_types();
// nullptr when `dds_name` is not one of ours.
const MessageType* find_message_type(const std::string& dds_name);

// "pkg::msg::dds_::Name_" -> "pkg/msg/Name" (the ROS 2 spelling); other names unchanged.
std::string ros_type_name(const std::string& dds_type_name);

}  // namespace qavatar_msgs::introspection
