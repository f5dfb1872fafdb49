#pragma once

// Argument parsing shared by the introspection verbs (`qavatar topic`, `qavatar node`): flags
// as `--name VALUE` or `--name=VALUE`; every mistake is a ConfigError naming the flag (exit 2).
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/node.hpp"

namespace qavatar_msgs::verbs {

// The CLI's own participant. Names starting with '_' are hidden from `qavatar node list`, as
// ROS 2 hides its CLI's nodes.
inline const char* const kCliNodeName = "_qavatar_cli";
// Its options: with ROS_SECURITY_ENABLE=true, the read-only enclave of the shipped policy
// (config/security/policy_ur5e.xml; ROS_SECURITY_ENCLAVE_OVERRIDE picks another); with
// ROS_DISCOVERY_SERVER, a super client.
inline NodeOptions cli_node_options() {
  NodeOptions o;
  o.enclave = "/introspection";
  o.discovery_super_client = true;  // through a discovery server: the whole graph, as ROS 2's CLI
  return o;
}

// Whether the command line asks for help: -h or --help anywhere, or `help` as the subcommand.
inline bool asks_for_help(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help" || (i == 1 && a == "help")) return true;
  }
  return false;
}

class ArgCursor {
 public:
  ArgCursor(int argc, char** argv, int first) : argc_(argc), argv_(argv), i_(first) {}

  bool done() const { return i_ >= argc_; }
  const char* peek() const { return argv_[i_]; }
  std::string next() { return argv_[i_++]; }

  // Consumes `name` when it is the current argument.
  bool flag(const char* name) {
    if (done() || std::string(peek()) != name) return false;
    ++i_;
    return true;
  }
  // Consumes `name VALUE` or `name=VALUE` (either of two spellings, `alias` may be null).
  bool option(const char* name, const char* alias, std::string* value) {
    if (done()) return false;
    const std::string arg = peek();
    for (const char* n : {name, alias}) {
      if (n == nullptr) continue;
      const std::string prefix = std::string(n) + "=";
      if (arg.compare(0, prefix.size(), prefix) == 0) {
        *value = arg.substr(prefix.size());
        ++i_;
        return true;
      }
      if (arg == n) {
        if (i_ + 1 >= argc_) throw ConfigError(std::string(n) + " needs a value");
        *value = argv_[i_ + 1];
        i_ += 2;
        return true;
      }
    }
    return false;
  }

 private:
  int argc_;
  char** argv_;
  int i_;
};

// A duration in seconds: 0 to 1e6 (larger ones would overflow the clocks' durations).
inline double parse_seconds(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v) || v < 0 || v > 1e6) {
    throw ConfigError(flag + " '" + text + "' is not a duration in seconds (0 to 1e6)");
  }
  return v;
}

// A count: an integer >= `min`.
inline size_t parse_count(const std::string& flag, const std::string& text, size_t min) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < static_cast<long long>(min)) {
    throw ConfigError(flag + " '" + text + "' is not an integer >= " + std::to_string(min));
  }
  return static_cast<size_t>(v);
}

inline ConfigError unknown_argument(const std::string& verb, const std::string& arg) {
  return ConfigError("unknown argument '" + arg + "' for '" + verb + "' (see " + verb + " --help)");
}

}  // namespace qavatar_msgs::verbs
