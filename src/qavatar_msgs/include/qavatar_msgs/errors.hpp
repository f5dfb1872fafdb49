#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace qavatar_msgs {

// A usage or configuration mistake: a bad flag, parameter, file or name. Exit code 2.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Exit codes shared by every qavatar executable.
constexpr int kExitSuccess = 0;
constexpr int kExitFailure = 1;  // runtime failure (e.g. a DDS entity could not be created)
constexpr int kExitUsage = 2;    // usage or configuration error
constexpr int kExitDdsHung = 3;  // a DDS call never returned (call_watchdog.hpp): respawn me

// Runs `body` and maps exceptions to exit codes: ConfigError -> 2, any other -> 1.
// Prints one line "<program>: error: <what>" to stderr for either.
int guarded_main(const std::string& program, const std::function<int()>& body);

}  // namespace qavatar_msgs
