#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "qavatar_msgs/type_support.hpp"
#include "qavatar_msgs/wire.hpp"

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

// Strict decoding (wire.hpp): throws std::runtime_error naming why the bytes are not a T.
template <typename T>
T deserialize(const std::vector<uint8_t>& bytes) {
  T msg;
  const DecodeStatus s = decode(bytes.data(), bytes.size(), &msg);
  if (s != DecodeStatus::kOk) {
    throw std::runtime_error(std::string("CDR deserialization failed: ") + decode_status_name(s));
  }
  return msg;
}

}  // namespace qavatar_msgs
