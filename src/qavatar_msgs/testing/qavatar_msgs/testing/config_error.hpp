#pragma once

// Test helper of any package: the message of the ConfigError a call throws. Header-only.
#include <string>

#include "qavatar_msgs/errors.hpp"

namespace qavatar_msgs::testing {

// The message of the ConfigError `f` throws ("" when it throws none; other exceptions pass).
template <typename F>
std::string config_error(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace qavatar_msgs::testing
