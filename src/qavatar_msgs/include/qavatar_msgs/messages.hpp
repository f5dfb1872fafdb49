#pragma once

// Every qavatar message type (generated from msg/*.idl) and small helpers to fill them.
#include <chrono>

#include "qavatar_msgs/type_support.hpp"

namespace qavatar_msgs {

// Wall-clock stamp (system_clock) as a Time message.
inline msg::Time now_stamp() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  msg::Time t;
  t.sec(static_cast<int32_t>(ns / 1000000000));
  t.nanosec(static_cast<uint32_t>(ns % 1000000000));
  return t;
}

}  // namespace qavatar_msgs
