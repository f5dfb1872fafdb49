#include "qavatar_msgs/discovery.hpp"

#include <arpa/inet.h>
#include <netdb.h>

#include <cstdlib>
#include <sstream>

#include "qavatar_msgs/errors.hpp"

namespace qavatar_msgs {

namespace {

std::string variable(const char* name) {
  const char* v = std::getenv(name);
  return v == nullptr ? std::string() : std::string(v);
}

DiscoveryEnvironment::Range parse_range(const std::string& text) {
  using Range = DiscoveryEnvironment::Range;
  if (text.empty() || text == "SUBNET" || text == "SYSTEM_DEFAULT") return Range::kSubnet;
  if (text == "LOCALHOST") return Range::kLocalhost;
  if (text == "OFF") return Range::kOff;
  throw ConfigError("ROS_AUTOMATIC_DISCOVERY_RANGE '" + text +
                    "' is not one of SUBNET, LOCALHOST, OFF, SYSTEM_DEFAULT");
}

// One host of ROS_STATIC_PEERS as an IPv4 address (a name is resolved once, here).
std::string peer_address(const std::string& peer, const std::string& all) {
  in_addr parsed{};
  if (inet_pton(AF_INET, peer.c_str(), &parsed) == 1) return peer;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(peer.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr) {
    throw ConfigError("ROS_STATIC_PEERS '" + all + "': peer '" + peer +
                      "' is not an IPv4 address nor a name that resolves to one (" +
                      gai_strerror(rc) + ")");
  }
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, text, sizeof text);
  freeaddrinfo(found);
  return text;
}

double parse_lease(const std::string& text) {
  if (text.empty()) return 0.0;
  char* end = nullptr;
  const double s = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !(s >= 0.5) || s > 86400) {
    throw ConfigError("QAVATAR_DDS_LEASE_S '" + text + "' is not seconds in 0.5..86400");
  }
  return s;
}

}  // namespace

DiscoveryEnvironment DiscoveryEnvironment::from_environment() {
  DiscoveryEnvironment e;
  e.range = parse_range(variable("ROS_AUTOMATIC_DISCOVERY_RANGE"));
  const std::string peers = variable("ROS_STATIC_PEERS");
  std::istringstream list(peers);
  for (std::string peer; std::getline(list, peer, ';');) {
    const size_t first = peer.find_first_not_of(" \t");
    if (first == std::string::npos) continue;  // empty entries, as ROS 2 allows
    peer = peer.substr(first, peer.find_last_not_of(" \t") - first + 1);
    if (peer.find(':') != std::string::npos) {
      throw ConfigError("ROS_STATIC_PEERS '" + peers + "': peer '" + peer +
                        "' has a port; give hosts only (the ports follow from ROS_DOMAIN_ID)");
    }
    e.static_peers.push_back(peer_address(peer, peers));
  }
  e.lease_s = parse_lease(variable("QAVATAR_DDS_LEASE_S"));
  return e;
}

const char* range_name(DiscoveryEnvironment::Range range) {
  switch (range) {
    case DiscoveryEnvironment::Range::kSubnet:
      return "SUBNET";
    case DiscoveryEnvironment::Range::kLocalhost:
      return "LOCALHOST";
    case DiscoveryEnvironment::Range::kOff:
      return "OFF";
  }
  return "?";
}

}  // namespace qavatar_msgs
