// Discovery without a server, from ROS 2's variables (discovery.hpp): the range switches
// multicast off, static peers are reached by unicast, and the announced lease decides how soon a
// killed peer is dropped. Each case sets the variables for the nodes it creates and restores them.
#include <gtest/gtest.h>

#include <signal.h>

#include <cstdlib>
#include <iostream>

#include "qavatar_msgs/discovery.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/testing/child_process.hpp"

namespace qm = qavatar_msgs;
using Range = qm::DiscoveryEnvironment::Range;
using namespace std::chrono_literals;

namespace {

// Sets the discovery variables for its scope (an empty value unsets one).
class Variables {
 public:
  Variables(const std::string& range, const std::string& peers, const std::string& lease = "") {
    set("ROS_AUTOMATIC_DISCOVERY_RANGE", range);
    set("ROS_STATIC_PEERS", peers);
    set("QAVATAR_DDS_LEASE_S", lease);
  }
  ~Variables() {
    for (const char* name :
         {"ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_STATIC_PEERS", "QAVATAR_DDS_LEASE_S"}) {
      unsetenv(name);
    }
  }
  Variables(const Variables&) = delete;
  Variables& operator=(const Variables&) = delete;

 private:
  static void set(const char* name, const std::string& value) {
    if (value.empty()) {
      unsetenv(name);
    } else {
      setenv(name, value.c_str(), 1);
    }
  }
};

std::string config_error(const std::string& range, const std::string& peers,
                         const std::string& lease) {
  Variables v(range, peers, lease);
  try {
    qm::DiscoveryEnvironment::from_environment();
  } catch (const qm::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Discovery, TheVariablesAreReadAsRos2SpellsThem) {
  {
    Variables v("", "");
    const auto e = qm::DiscoveryEnvironment::from_environment();
    EXPECT_EQ(e.range, Range::kSubnet);
    EXPECT_TRUE(e.static_peers.empty());
    EXPECT_EQ(e.lease_s, 0.0);
    EXPECT_FALSE(e.customised());
  }
  {
    Variables v("SYSTEM_DEFAULT", "", "");
    EXPECT_EQ(qm::DiscoveryEnvironment::from_environment().range, Range::kSubnet);
  }
  {
    Variables v("LOCALHOST", "", "2.5");
    const auto e = qm::DiscoveryEnvironment::from_environment();
    EXPECT_EQ(e.range, Range::kLocalhost);
    EXPECT_EQ(e.lease_s, 2.5);
    EXPECT_TRUE(e.customised());
  }
  {  // empty entries and blanks are skipped, a name is resolved
    Variables v("OFF", " 10.1.2.3 ;;localhost; ");
    const auto e = qm::DiscoveryEnvironment::from_environment();
    EXPECT_EQ(e.range, Range::kOff);
    EXPECT_EQ(e.static_peers, (std::vector<std::string>{"10.1.2.3", "127.0.0.1"}));
    EXPECT_STREQ(qm::range_name(e.range), "OFF");
  }
}

TEST(Discovery, AMalformedValueIsAConfigErrorNamingIt) {
  EXPECT_NE(config_error("subnet", "", "").find("ROS_AUTOMATIC_DISCOVERY_RANGE 'subnet'"),
            std::string::npos);
  EXPECT_NE(config_error("", "10.0.0.2:7410", "").find("peer '10.0.0.2:7410' has a port"),
            std::string::npos);
  const std::string unresolved = config_error("", "10.0.0.2;no-such-host.invalid", "");
  EXPECT_NE(unresolved.find("peer 'no-such-host.invalid'"), std::string::npos) << unresolved;
  for (const char* lease : {"0", "0.1", "abc", "3s", "-1", "1e9"}) {
    EXPECT_NE(config_error("", "", lease).find(std::string("QAVATAR_DDS_LEASE_S '") + lease),
              std::string::npos)
        << lease;
  }
  // A node refuses to start on it (the entry points map ConfigError to exit code 2).
  Variables v("NONE", "");
  EXPECT_THROW(qm::Node("refused", {qm::testing::private_domain(), ""}), qm::ConfigError);
}

// Whether two nodes of this process, under the variables `v` set, match on a topic in `within`.
bool two_nodes_match(std::chrono::duration<double> within) {
  const int domain = qm::testing::private_domain();
  qm::Node a("discovery_a", {domain, ""});
  qm::Node b("discovery_b", {domain, ""});
  auto sub = a.create_subscription<qm::msg::PolicyWeights>("/test/discovery", qm::Qos::latched(),
                                                           [](const qm::msg::PolicyWeights&) {});
  auto pub = b.create_publisher<qm::msg::PolicyWeights>("/test/discovery", qm::Qos::latched());
  return sub->wait_for_matched(1, within);
}

TEST(Discovery, OffFindsNobodyAndStaticPeersAreFoundWithoutMulticast) {
  {
    Variables v("OFF", "");
    EXPECT_FALSE(two_nodes_match(3s)) << "OFF discovered a node without any peer";
  }
  {
    Variables v("OFF", "127.0.0.1");
    EXPECT_TRUE(two_nodes_match(10s)) << "the static peer 127.0.0.1 was not discovered";
  }
  {
    Variables v("LOCALHOST", "");
    EXPECT_TRUE(two_nodes_match(10s)) << "LOCALHOST did not discover a node of this host";
  }
}

// A peer killed with SIGKILL says nothing: it is dropped when the lease it announced runs out
// (QAVATAR_DDS_LEASE_S=1: within 4 s, room for a loaded machine), where Fast DDS's default
// (20 s) keeps it matched past 6 s.
TEST(Discovery, AKilledPeerIsDroppedWhenItsAnnouncedLeaseRunsOut) {
  const int domain = qm::testing::private_domain();
  qm::Node node("lease_watcher", {domain, ""});
  auto sub = node.create_subscription<qm::msg::PolicyWeights>("/test/policy", qm::Qos::latched(),
                                                              [](const qm::msg::PolicyWeights&) {});
  auto kill_and_time = [&](const std::string& lease) {
    Variables v("", "", lease);
    qm::testing::Child peer(QAVATAR_TEST_PEER, {"-p", "mode:=latched", "-p", "count:=1"}, domain);
    EXPECT_EQ(peer.read_until_containing("ready"), "ready");
    EXPECT_TRUE(sub->wait_for_matched(1, 10s));
    peer.signal(SIGKILL);
    peer.wait(10s);
    const auto killed = std::chrono::steady_clock::now();
    while (sub->matched() > 0 && std::chrono::steady_clock::now() - killed < 6s) {
      std::this_thread::sleep_for(20ms);
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  };
  const double short_lease = kill_and_time("1");
  std::cout << "a peer with a 1 s lease was dropped " << short_lease << " s after SIGKILL\n";
  EXPECT_LT(short_lease, 4.0) << "a peer with a 1 s lease was still matched " << short_lease
                              << " s after SIGKILL";
  const double default_lease = kill_and_time("");
  EXPECT_GE(default_lease, 6.0) << "a peer with the default 20 s lease was dropped after "
                                << default_lease << " s";
}

}  // namespace
