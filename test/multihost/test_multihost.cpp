// The graph across hosts: each host a network namespace of this test, joined by veth pairs to a
// bridge, multicast off on every link, discovery through a Fast DDS discovery server
// (ROS_DISCOVERY_SERVER, `fastdds discovery`). Needs root (CAP_NET_ADMIN), as CI has.
#include <signal.h>
#include <sys/types.h>

#include <cstdlib>
#include <fstream>
#include <set>

#include "../graph/graph_harness.hpp"

namespace {

using namespace qavatar_graph_test;
const char* kIp = "/usr/sbin/ip";
const char* kBridge = "/usr/sbin/bridge";
const char* kFastdds = "/usr/bin/fastdds";

// Runs `ip ARGS...`; its exit code (output into `*out`).
int ip(const std::vector<std::string>& args, std::string* out = nullptr) {
  Child c(kIp, args, 0, /*merge_stderr=*/true);
  std::string text = c.read_all();
  if (out != nullptr) *out = text;
  return c.wait(30s);
}

// Namespaces "qamh<pid>_<name>" and a bridge namespace "qamh<pid>_sw"; hosts get 10.X.Y.<i+1>/24
// with X.Y from the pid (a subnet per test process). Removed on destruction, and any left by a
// run that was killed (its pid gone) at construction.
class Hosts {
 public:
  explicit Hosts(const std::vector<std::string>& names) {
    remove_stale();
    const int pid = static_cast<int>(getpid());
    prefix_ = "qamh" + std::to_string(pid) + "_";
    subnet_ = "10." + std::to_string(100 + pid % 100) + "." + std::to_string(pid / 100 % 250) + ".";
    must({"netns", "add", prefix_ + "sw"});
    // Multicast does not cross the links (a network without it, as the discovery server is
    // for): the bridge floods no multicast (no snooping, no flooding on any port); an interface
    // flag alone does not stop the kernel from sending it.
    in_sw({"link", "add", "br0", "type", "bridge", "mcast_snooping", "0"});
    in_sw({"link", "set", "br0", "up"});
    for (size_t i = 0; i < names.size(); ++i) {
      const std::string ns = prefix_ + names[i],
                        host_end = "qa" + std::to_string(pid) + "h" + std::to_string(i),
                        sw_end = "qa" + std::to_string(pid) + "s" + std::to_string(i);
      must({"netns", "add", ns});
      namespaces_.push_back(ns);
      must({"link", "add", host_end, "type", "veth", "peer", "name", sw_end});
      must({"link", "set", host_end, "netns", ns});
      must({"link", "set", sw_end, "netns", prefix_ + "sw"});
      in_sw({"link", "set", sw_end, "master", "br0"});
      in_sw({"link", "set", sw_end, "multicast", "off"});
      must_bridge({"-n", prefix_ + "sw", "link", "set", "dev", sw_end, "mcast_flood", "off"});
      in_sw({"link", "set", sw_end, "up"});
      for (const auto& cmd : std::vector<std::vector<std::string>>{
               {"link", "set", "lo", "up"},
               {"addr", "add", address(i) + "/24", "dev", host_end},
               {"link", "set", host_end, "multicast", "off"},
               {"link", "set", host_end, "up"}}) {
        std::vector<std::string> args = {"-n", ns};
        args.insert(args.end(), cmd.begin(), cmd.end());
        must(args);
      }
      index_[names[i]] = i;
    }
  }
  ~Hosts() {
    for (const auto& ns : namespaces_) ip({"netns", "del", ns});
    ip({"netns", "del", prefix_ + "sw"});
  }
  std::string address(size_t i) const { return subnet_ + std::to_string(i + 1); }
  std::string ns(const std::string& host) const { return prefix_ + host; }
  std::string address(const std::string& host) const { return address(index_.at(host)); }
  // A process on `host`: `ip netns exec NS EXE ARGS...` (the environment goes with it).
  std::unique_ptr<Child> run(const std::string& host, const std::string& exe,
                             std::vector<std::string> args, int domain, bool merge = false) const {
    args.insert(args.begin(), {"netns", "exec", prefix_ + host, exe});
    return std::make_unique<Child>(kIp, args, domain, merge);
  }

 private:
  static void must(const std::vector<std::string>& args) {
    std::string out;
    if (ip(args, &out) != 0) {
      std::string cmd = "ip";
      for (const auto& a : args) cmd += " " + a;
      throw std::runtime_error(cmd + " failed: " + out);
    }
  }
  static void must_bridge(const std::vector<std::string>& args) {
    Child c(kBridge, args, 0, /*merge_stderr=*/true);
    std::string text = c.read_all();
    if (c.wait(30s) != 0) throw std::runtime_error("bridge " + args.back() + " failed: " + text);
  }
  void in_sw(std::vector<std::string> args) const {
    args.insert(args.begin(), {"-n", prefix_ + "sw"});
    must(args);
  }
  static void remove_stale() {
    std::string list;
    ip({"netns", "list"}, &list);
    std::istringstream lines(list);
    for (std::string line; std::getline(lines, line);) {
      const std::string name = line.substr(0, line.find(' '));
      if (name.rfind("qamh", 0) != 0) continue;
      const int owner = std::atoi(name.c_str() + 4);
      if (owner > 0 && kill(owner, 0) != 0) ip({"netns", "del", name});
    }
  }
  std::string prefix_, subnet_;
  std::vector<std::string> namespaces_;
  std::map<std::string, size_t> index_;
};

// An environment variable for the children started in its scope.
struct ScopedVariable {
  ScopedVariable(std::string name, const std::string& value) : name_(std::move(name)) {
    setenv(name_.c_str(), value.c_str(), 1);
  }
  ~ScopedVariable() { unsetenv(name_.c_str()); }
  ScopedVariable(const ScopedVariable&) = delete;
  ScopedVariable& operator=(const ScopedVariable&) = delete;

 private:
  std::string name_;
};

// ROS_DISCOVERY_SERVER for the children started in its scope (unset: multicast discovery).
struct DiscoveryServerVariable : ScopedVariable {
  explicit DiscoveryServerVariable(const std::string& value)
      : ScopedVariable("ROS_DISCOVERY_SERVER", value) {}
};

// The topics `qavatar topic list` sees from `host`.
std::string topics_seen(const Hosts& hosts, const std::string& host, int domain) {
  auto cli = hosts.run(host, QAVATAR_CLI, {"topic", "list", "--wait", "4"}, domain, true);
  std::string text = cli->read_all();
  EXPECT_EQ(cli->wait(30s), 0) << text;
  return text;
}

std::vector<std::string> sim_args(const std::string& run) {
  return with_params({"task:=door", "robot:=ur5e", "horizon:=100", "namespace:=ur5e",
                      "learner_protocol:=true", "run:=" + run, "seed:=3"});
}

// Without a server, multicast off, nothing crosses hosts (the negative control); with the
// server on a third host, the CLI on the learner's host sees the sim's topics.
TEST(MultiHost, DiscoveryCrossesHostsOnlyThroughTheServer) {
  Hosts hosts({"arm", "learner", "server"});
  const int domain = qm::testing::private_domain();
  const std::string dir = temp_dir("multihost_discovery");
  auto sim = hosts.run("arm", QAVATAR_SIM_NODE, sim_args(dir + "/run"), domain);
  const std::string alone = topics_seen(hosts, "learner", domain);
  EXPECT_EQ(alone.find("/ur5e/robot_state"), std::string::npos)
      << "discovered across hosts without a server, multicast off:\n"
      << alone;
  sim->signal(SIGINT);
  EXPECT_EQ(sim->wait(30s), 0);

  const std::string server = hosts.address("server") + ":11811";
  auto ds = hosts.run("server", kFastdds,
                      {"discovery", "-i", "0", "-l", hosts.address("server"), "-p", "11811"},
                      domain, true);
  DiscoveryServerVariable variable(server);
  sim = hosts.run("arm", QAVATAR_SIM_NODE, sim_args(dir + "/run"), domain);
  bool seen = false;
  for (int attempt = 0; attempt < 5 && !seen; ++attempt)
    seen = topics_seen(hosts, "learner", domain).find("/ur5e/robot_state") != std::string::npos;
  EXPECT_TRUE(seen) << "the CLI on another host did not see the sim through " << server;
  sim->signal(SIGINT);
  EXPECT_EQ(sim->wait(30s), 0);
  ds->signal(SIGINT);
  ds->wait(30s);
}

// The three hosts of a transfer: the discovery server on "server", sim and policy node on
// "arm" (started and ready), ROS_DISCOVERY_SERVER set for what starts after them.
struct ThreeHostGraph {
  explicit ThreeHostGraph(const std::string& name)
      : dir(temp_dir(name)),
        run(dir + "/run"),
        server(hosts.run("server", kFastdds,
                         {"discovery", "-i", "0", "-l", hosts.address("server"), "-p", "11811"},
                         domain, true)),
        variable(hosts.address("server") + ":11811"),
        sim(hosts.run("arm", QAVATAR_SIM_NODE, sim_args(run), domain)),
        policy(hosts.run("arm", QAVATAR_POLICY_NODE,
                         with_params({"namespace:=ur5e", "mode:=training"}), domain)) {
    EXPECT_EQ(sim->read_until_containing("sim_node ready"), "sim_node ready");
    EXPECT_EQ(policy->read_until_containing("policy_node ready"), "policy_node ready");
  }
  std::unique_ptr<Child> learner(int64_t steps, int64_t interval) {
    return hosts.run("learner", QAVATAR_LEARNER_NODE,
                     {"--params-file", learner_params(dir, steps, interval), "-p", "out:=" + run},
                     domain, /*merge=*/true);
  }
  void stop_arm() {
    for (auto* c : {sim.get(), policy.get()}) c->signal(SIGINT);
    for (auto* c : {sim.get(), policy.get()}) EXPECT_EQ(c->wait(30s), 0);
  }
  Hosts hosts{{"arm", "learner", "server"}};
  int domain = qm::testing::private_domain();
  std::string dir, run;
  std::unique_ptr<Child> server;
  DiscoveryServerVariable variable;
  std::unique_ptr<Child> sim, policy;
};

// The transfer across hosts: sim and policy node on the arm's host, the learner on another,
// the discovery server on a third. A short run trains on every transition once.
TEST(MultiHost, ALearnerOnAnotherHostTrainsOnEveryTransition) {
  ThreeHostGraph g("multihost_train");
  auto learner = g.learner(2000, 1000);
  std::string log;
  const std::string line = learner->read_until_containing("learner_node stats", &log);
  ASSERT_EQ(learner->wait(120s), 0) << log;
  const Stats l = parse_stats(line);
  EXPECT_EQ(l.at("steps"), 2000u);
  EXPECT_EQ(l.at("inserted"), 2000u);
  EXPECT_EQ(l.at("duplicates"), 0u);
  EXPECT_EQ(l.at("gaps"), 0u);
  EXPECT_TRUE(fs::exists(g.run + "/checkpoints/latest"));
  g.stop_arm();
}

// Faults during a run across hosts: the discovery server killed (the graph discovered already
// keeps training), then the arm's link cut for 5 s (the credit protocol holds the sim, nothing
// is lost or trained on twice, training goes on when the link is back).
TEST(MultiHost, AKilledServerAndACutLinkLoseNoTransition) {
  ThreeHostGraph g("multihost_faults");
  auto learner = g.learner(8000, 0);
  std::string log;
  ASSERT_NE(learner->read_until_containing("admitted env 0", &log), "") << log;
  std::this_thread::sleep_for(1s);
  g.server->signal(SIGKILL);  // discovery is over: the matched endpoints stay matched
  g.server->wait(10s);
  std::this_thread::sleep_for(2s);
  const std::string arm_link = "qa" + std::to_string(getpid()) + "h0";
  ASSERT_EQ(ip({"-n", g.hosts.ns("arm"), "link", "set", arm_link, "down"}), 0);
  std::this_thread::sleep_for(5s);
  ASSERT_EQ(ip({"-n", g.hosts.ns("arm"), "link", "set", arm_link, "up"}), 0);
  const std::string line = learner->read_until_containing("learner_node stats", &log);
  ASSERT_EQ(learner->wait(180s), 0) << log;
  const Stats l = parse_stats(line);
  EXPECT_EQ(l.at("steps"), 8000u) << log;
  EXPECT_EQ(l.at("inserted"), 8000u);
  EXPECT_EQ(l.at("duplicates"), 0u);
  EXPECT_EQ(l.at("gaps"), 0u);
  g.stop_arm();
}

// An unreachable server is reported within the lease (20 s; the first report after 5 s) and
// retried: once a server is started there, the node reaches it.
TEST(MultiHost, AnUnreachableServerIsReportedAndReachedOnceItIsUp) {
  const int domain = qm::testing::private_domain();
  const std::string port = std::to_string(20000 + getpid() % 20000);
  DiscoveryServerVariable variable("127.0.0.1:" + port);
  Child sim(QAVATAR_SIM_NODE, with_params({"task:=door", "robot:=ur5e", "namespace:=ur5e"}), domain,
            /*merge_stderr=*/true);
  Deadline deadline(sim, 60s);
  const auto start = std::chrono::steady_clock::now();
  std::string log;
  const std::string warning = sim.read_until_containing("no discovery server reached yet", &log);
  const double after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(warning.find("127.0.0.1:" + port), std::string::npos) << log;
  EXPECT_LT(after_s, 20.0);
  Child server(kFastdds, {"discovery", "-i", "0", "-l", "127.0.0.1", "-p", port}, domain, true);
  const std::string reached = sim.read_until_containing("reached the discovery server", &log);
  EXPECT_FALSE(reached.empty()) << log;
  deadline.disarm();
  sim.signal(SIGINT);
  EXPECT_EQ(sim.wait(30s), 0);
  server.signal(SIGINT);
  server.wait(30s);
}

// A malformed ROS_DISCOVERY_SERVER is a usage error naming it, in every node and the CLI.
TEST(MultiHost, AMalformedDiscoveryServerValueIsAUsageError) {
  const int domain = qm::testing::private_domain();
  DiscoveryServerVariable variable("10.0.0.1:notaport");
  for (const char* exe : {QAVATAR_SIM_NODE, QAVATAR_POLICY_NODE}) {
    Child node(exe, {}, domain, /*merge_stderr=*/true);
    std::string text = node.read_all();
    EXPECT_EQ(node.wait(30s), 2) << exe << "\n" << text;
    EXPECT_NE(text.find("ROS_DISCOVERY_SERVER '10.0.0.1:notaport'"), std::string::npos) << text;
  }
  Child cli(QAVATAR_CLI, {"node", "list", "--wait", "0"}, domain, /*merge_stderr=*/true);
  std::string text = cli.read_all();
  EXPECT_EQ(cli.wait(30s), 2) << text;
}

// So are a malformed discovery range, static peer or lease.
TEST(MultiHost, AMalformedRangePeerOrLeaseIsAUsageError) {
  const int domain = qm::testing::private_domain();
  for (const auto& [name, value] : std::vector<std::pair<std::string, std::string>>{
           {"ROS_AUTOMATIC_DISCOVERY_RANGE", "everywhere"},
           {"ROS_STATIC_PEERS", "10.0.0.2:7410"},
           {"QAVATAR_DDS_LEASE_S", "0"}}) {
    ScopedVariable variable(name, value);
    Child node(QAVATAR_SIM_NODE, {}, domain, /*merge_stderr=*/true);
    std::string text = node.read_all();
    EXPECT_EQ(node.wait(30s), 2) << name << "\n" << text;
    EXPECT_NE(text.find(name), std::string::npos) << text;
  }
}

// Without a server and with multicast off on the links: ROS_AUTOMATIC_DISCOVERY_RANGE=OFF and
// each host naming the other in ROS_STATIC_PEERS, the CLI on one host sees the other's sim.
TEST(MultiHost, StaticPeersCrossHostsWithMulticastOff) {
  Hosts hosts({"arm", "learner"});
  const int domain = qm::testing::private_domain();
  const std::string dir = temp_dir("multihost_peers");
  ScopedVariable range("ROS_AUTOMATIC_DISCOVERY_RANGE", "OFF");
  std::unique_ptr<Child> sim;
  {
    ScopedVariable peers("ROS_STATIC_PEERS", hosts.address("learner"));
    sim = hosts.run("arm", QAVATAR_SIM_NODE, sim_args(dir + "/run"), domain);
  }
  EXPECT_EQ(sim->read_until_containing("sim_node ready"), "sim_node ready");
  ScopedVariable peers("ROS_STATIC_PEERS", hosts.address("arm"));
  const std::string seen = topics_seen(hosts, "learner", domain);
  EXPECT_NE(seen.find("/ur5e/robot_state"), std::string::npos)
      << "the static peer " << hosts.address("arm") << " was not discovered:\n"
      << seen;
  sim->signal(SIGINT);
  EXPECT_EQ(sim->wait(30s), 0);
}

// A discovery server whose participant announces a short lease (so that its clients notice a
// restart within it, as the nodes do with QAVATAR_DDS_LEASE_S).
std::string server_profile(const std::string& dir, int lease_s) {
  const std::string path = dir + "/discovery_server.xml";
  std::ofstream(path)
      << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
         "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>\n"
         "<participant profile_name=\"server\" is_default_profile=\"true\"><rtps><builtin>\n"
         "<discovery_config><discoveryProtocol>SERVER</discoveryProtocol>\n"
         "<leaseDuration><sec>"
      << lease_s
      << "</sec></leaseDuration>\n"
         "<leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>\n"
         "</discovery_config></builtin></rtps></participant></profiles></dds>\n";
  return path;
}

// Two arms on two hosts feed one learner, every node with a 3 s lease. The discovery server is
// killed and restarted, and a sim started after that joins the running learner; then the first
// arm's host is lost (its processes killed, its link deleted): the learner says so within the
// lease, lists it in TrainingStatus.sims_lost and trains on with the other arm.
TEST(MultiHost, ASimJoinsAfterAServerRestartAndALostHostIsNoticedWithinTheLease) {
  constexpr int kLeaseS = 3;
  Hosts hosts({"arm_a", "arm_b", "learner", "server"});
  const int domain = qm::testing::private_domain();
  const std::string dir = temp_dir("multihost_lost_host"), run = dir + "/run";
  ScopedVariable lease("QAVATAR_DDS_LEASE_S", std::to_string(kLeaseS));
  const std::string profile = server_profile(dir, kLeaseS);
  auto start_server = [&] {
    return hosts.run(
        "server", kFastdds,
        {"discovery", "-i", "0", "-l", hosts.address("server"), "-p", "11811", "-x", profile},
        domain, true);
  };
  auto server = start_server();
  DiscoveryServerVariable variable(hosts.address("server") + ":11811");
  auto arm = [&](const std::string& host, const std::string& ns, int env_id) {
    std::vector<std::unique_ptr<Child>> nodes;
    nodes.push_back(
        hosts.run(host, QAVATAR_SIM_NODE,
                  with_params({"task:=door", "robot:=ur5e", "horizon:=100", "namespace:=" + ns,
                               "env_id:=" + std::to_string(env_id), "learner_protocol:=true",
                               "run:=" + run, "seed:=" + std::to_string(3 + env_id)}),
                  domain));
    nodes.push_back(hosts.run(host, QAVATAR_POLICY_NODE,
                              with_params({"namespace:=" + ns, "mode:=training"}), domain));
    EXPECT_EQ(nodes[0]->read_until_containing("sim_node ready"), "sim_node ready");
    return nodes;
  };
  auto arm_a = arm("arm_a", "ur5e_a", 0);
  const std::string params = learner_params(dir, 1000000, 0);
  std::ofstream(params, std::ios::app)
      << "    learner: {namespaces: [ur5e_a, ur5e_b], all_sims_wait_s: 0}\n";
  auto learner = hosts.run("learner", QAVATAR_LEARNER_NODE,
                           {"--params-file", params, "-p", "out:=" + run}, domain, true);
  Deadline deadline(*learner, 120s);  // each wait below fails rather than hangs
  std::string log;
  ASSERT_NE(learner->read_until_containing("admitted env 0", &log), "") << log;

  server->signal(SIGKILL);
  server->wait(10s);
  std::this_thread::sleep_for(1s);
  server = start_server();
  auto arm_b = arm("arm_b", "ur5e_b", 1);
  ASSERT_NE(learner->read_until_containing("admitted env 1", &log), "")
      << "a sim started after the server's restart did not join:\n"
      << log;
  std::this_thread::sleep_for(2s);  // both arms train

  for (auto& c : arm_a) c->signal(SIGKILL);
  for (auto& c : arm_a) c->wait(10s);
  ASSERT_EQ(ip({"-n", hosts.ns("arm_a"), "link", "del", "qa" + std::to_string(getpid()) + "h0"}),
            0);
  const auto lost_at = std::chrono::steady_clock::now();
  ASSERT_NE(learner->read_until_containing("lost the sim on /ur5e_a", &log), "") << log;
  const double noticed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - lost_at).count();
  std::cout << "the lost host was noticed " << noticed_s << " s after its link was deleted\n";
  EXPECT_LT(noticed_s, kLeaseS + 3.0) << "the learner noticed the lost host after " << noticed_s
                                      << " s (lease " << kLeaseS << " s)";

  auto echo =
      hosts.run("learner", QAVATAR_CLI,
                {"topic", "echo", "/qavatar/status", "--once", "--wait", "6"}, domain, true);
  const std::string status = echo->read_all();
  EXPECT_EQ(echo->wait(30s), 0) << status;
  EXPECT_NE(status.find("sims_live: 1"), std::string::npos) << status;
  const size_t lost = status.find("sims_lost:");
  ASSERT_NE(lost, std::string::npos) << status;
  EXPECT_NE(status.find("- ur5e_a", lost), std::string::npos) << status;
  const size_t steps = status.find("env_steps: ");
  ASSERT_NE(steps, std::string::npos) << status;
  const uint64_t steps_at_loss = std::strtoull(status.c_str() + steps + 11, nullptr, 10);

  std::this_thread::sleep_for(3s);  // training goes on with arm_b
  deadline.disarm();
  learner->signal(SIGINT);
  const std::string line = learner->read_until_containing("learner_node stats", &log);
  ASSERT_EQ(learner->wait(60s), 0) << log;
  const Stats l = parse_stats(line);
  EXPECT_EQ(l.at("sims_lost"), 1u);
  EXPECT_GT(l.at("steps"), steps_at_loss + 100) << "training stopped with the lost host";
  EXPECT_GT(l.at("inserted_env1"), 0u);
  EXPECT_EQ(l.at("duplicates"), 0u);
  EXPECT_EQ(l.at("gaps"), 0u);
  for (auto& c : arm_b) c->signal(SIGINT);
  for (auto& c : arm_b) EXPECT_EQ(c->wait(30s), 0);
  server->signal(SIGINT);
  server->wait(30s);
}

}  // namespace
