// The graph across hosts: each host a network namespace of this test, joined by veth pairs to a
// bridge, multicast off on every link, discovery through a Fast DDS discovery server
// (ROS_DISCOVERY_SERVER, `fastdds discovery`). Needs root (CAP_NET_ADMIN), as CI has.
#include <signal.h>
#include <sys/types.h>

#include <cstdlib>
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

// ROS_DISCOVERY_SERVER for the children started in its scope (unset: multicast discovery).
struct DiscoveryServerVariable {
  explicit DiscoveryServerVariable(const std::string& value) {
    setenv("ROS_DISCOVERY_SERVER", value.c_str(), 1);
  }
  ~DiscoveryServerVariable() { unsetenv("ROS_DISCOVERY_SERVER"); }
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
  std::atomic<bool> done{false};
  std::thread deadline([&] {  // never a hang: the node is stopped after 60 s
    for (int i = 0; i < 600 && !done; ++i) std::this_thread::sleep_for(100ms);
    if (!done) sim.signal(SIGINT);
  });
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
  done = true;
  deadline.join();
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

}  // namespace
