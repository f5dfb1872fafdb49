#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "qavatar_msgs/type_support.hpp"

namespace qavatar_msgs {

// CDR encoding of a message exactly as it travels on the wire (with encapsulation header).
template <typename T>
std::vector<uint8_t> serialize(const T& msg) {
  typename TypeSupportOf<T>::PubSubType type;
  T copy = msg;  // the generated serializer takes a non-const pointer
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  if (!type.serialize(&copy, &payload)) throw std::runtime_error("CDR serialization failed");
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

template <typename T>
T deserialize(const std::vector<uint8_t>& bytes) {
  typename TypeSupportOf<T>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<uint32_t>(bytes.size());
  T msg;
  if (!type.deserialize(&payload, &msg)) throw std::runtime_error("CDR deserialization failed");
  return msg;
}

}  // namespace qavatar_msgs
