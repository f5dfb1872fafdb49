#pragma once

// How a node finds its peers without a discovery server, from ROS 2's environment variables
// (docs/node_graph.md, "Across hosts"), and how soon a vanished peer is given up:
//   ROS_AUTOMATIC_DISCOVERY_RANGE  SUBNET (default, also SYSTEM_DEFAULT): multicast on the
//                                  subnet; LOCALHOST: no multicast, unicast to the participants
//                                  of this host; OFF: no automatic discovery at all;
//   ROS_STATIC_PEERS               hosts (addresses or names, ';'-separated) contacted by unicast
//                                  whatever the range, so that OFF + peers is discovery with
//                                  multicast switched off and no XML file;
//   QAVATAR_DDS_LEASE_S            the participant lease this node announces (Fast DDS: 20 s):
//                                  a peer hearing nothing from it for that long drops it and its
//                                  endpoints (a killed process, a lost host). Announced every
//                                  quarter lease.
// With ROS_DISCOVERY_SERVER set, the servers do the discovery and the range and peers are unused.
#include <string>
#include <vector>

namespace qavatar_msgs {

struct DiscoveryEnvironment {
  enum class Range { kSubnet, kLocalhost, kOff };
  Range range = Range::kSubnet;
  std::vector<std::string> static_peers;  // IPv4 addresses, names resolved
  double lease_s = 0.0;                   // 0: Fast DDS's default

  // Throws ConfigError naming the variable and its value when one is malformed or a peer's
  // name does not resolve to an IPv4 address.
  static DiscoveryEnvironment from_environment();
  // Whether it differs from Fast DDS's own default discovery.
  bool customised() const { return range != Range::kSubnet || !static_peers.empty(); }
};

// The name of `range` as ROS_AUTOMATIC_DISCOVERY_RANGE spells it.
const char* range_name(DiscoveryEnvironment::Range range);

// Participants per host a unicast peer is announced to (the metatraffic ports of participant
// ids 0..N-1 of the domain): every node is one participant, so a host runs at most this many.
constexpr int kParticipantsPerPeer = 32;

}  // namespace qavatar_msgs
