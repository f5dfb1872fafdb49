// DDS-Security across processes (docs/security.md): a keystore made with `qavatar security`
// from the shipped policy, the transfer graph trained secured, outsiders that neither hear nor
// move it, enclaves refused with their reason, and what loopback UDP carries, captured.
#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <random>

#include "../graph/graph_harness.hpp"
#include "qavatar_msgs/security/enclave.hpp"

namespace {

using namespace qavatar_graph_test;
namespace fdds = eprosima::fastdds::dds;
const char* kPolicy = QAVATAR_SHIPPED_POLICY;

// Runs `qavatar ARGS...` on `domain` and returns its exit code (its output into `*out`).
int qavatar(const std::vector<std::string>& args, int domain, std::string* out = nullptr) {
  Child c(QAVATAR_CLI, args, domain, /*merge_stderr=*/true);
  std::string text = c.read_all();
  if (out != nullptr) *out = text;
  return c.wait(60s);
}

// A keystore with every enclave of the shipped policy, each with its permissions.
std::string make_keystore(const std::string& dir, int domain) {
  const std::string ks = dir + "/keystore";
  std::string out;
  EXPECT_EQ(qavatar({"security", "create-keystore", ks}, domain, &out), 0) << out;
  for (const char* e : {"/ur5e/sim", "/ur5e/policy", "/ur5e_eval/sim", "/ur5e_eval/policy",
                        "/learner", "/introspection"}) {
    EXPECT_EQ(qavatar({"security", "create-enclave", ks, e}, domain, &out), 0) << out;
    EXPECT_EQ(qavatar({"security", "create-permission", ks, e, kPolicy}, domain, &out), 0) << out;
  }
  return ks;
}

// ROS_SECURITY_* for the children started in its scope (they inherit the environment).
struct SecuredChildren {
  explicit SecuredChildren(const std::string& keystore) {
    setenv("ROS_SECURITY_ENABLE", "true", 1);
    setenv("ROS_SECURITY_KEYSTORE", keystore.c_str(), 1);
    setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  }
  ~SecuredChildren() {
    for (const char* v : {"ROS_SECURITY_ENABLE", "ROS_SECURITY_KEYSTORE", "ROS_SECURITY_STRATEGY"})
      unsetenv(v);
  }
};

std::unique_ptr<Child> sim(const std::string& ns, int env_id, const std::string& run, int domain,
                           const std::string& role = "train", bool merge_stderr = false) {
  std::vector<std::string> args =
      with_params({"task:=door", "robot:=ur5e", "horizon:=100", "namespace:=" + ns,
                   "env_id:=" + std::to_string(env_id), "learner_protocol:=true", "role:=" + role,
                   "run:=" + run, "seed:=" + std::to_string(10 + env_id)});
  args.insert(args.end(), {"--enclave", "/" + ns + "/sim"});
  return std::make_unique<Child>(QAVATAR_SIM_NODE, args, domain, merge_stderr);
}

std::unique_ptr<Child> policy(const std::string& ns, const std::string& mode, int domain) {
  std::vector<std::string> args = with_params({"namespace:=" + ns, "mode:=" + mode});
  args.insert(args.end(), {"--enclave", "/" + ns + "/policy"});
  return std::make_unique<Child>(QAVATAR_POLICY_NODE, args, domain);
}

// An unsecured participant on every topic of the graph: what it hears, and actions it sends.
struct Outsider {
  explicit Outsider(int domain) : node("outsider", qm::NodeOptions{domain}) {
    auto count = [this](const auto&) { ++heard; };
    for (const std::string ns : {"/ur5e", "/ur5e_eval"}) {
      subs.push_back(node.create_subscription<qm::msg::Observation>(ns + "/observation",
                                                                    qm::Qos::reliable(), count));
      if (ns != "/ur5e") {  // on /ur5e/action it would hear its own actions
        subs.push_back(
            node.create_subscription<qm::msg::Action>(ns + "/action", qm::Qos::reliable(), count));
      }
      subs.push_back(node.create_subscription<qm::msg::Transition>(ns + "/transition",
                                                                   qm::Qos::reliable(), count));
      subs.push_back(node.create_subscription<qm::msg::RobotState>(ns + "/robot_state",
                                                                   qm::Qos::sensor_data(), count));
      subs.push_back(
          node.create_subscription<qm::msg::EnvSpec>(ns + "/env_spec", qm::Qos::latched(), count));
      subs.push_back(node.create_subscription<qm::msg::EpisodeSummary>(ns + "/episode",
                                                                       qm::Qos::reliable(), count));
    }
    subs.push_back(node.create_subscription<qm::msg::PolicyWeights>("/qavatar/policy",
                                                                    qm::Qos::latched(), count));
    subs.push_back(node.create_subscription<qm::msg::LearnerFeedback>("/qavatar/learner_feedback",
                                                                      qm::Qos::latched(), count));
    subs.push_back(node.create_subscription<qm::msg::TrainingStatus>("/qavatar/status",
                                                                     qm::Qos::reliable(), count));
    actions = node.create_publisher<qm::msg::Action>("/ur5e/action", qm::Qos::reliable());
  }
  // An action the sim would have to count (stale ids) or apply if it reached it.
  void push() {
    qm::msg::Action a;
    a.env_id(0);
    a.step(static_cast<uint32_t>(sent++ % 100));
    a.values(std::vector<float>(7, 0.9f));
    actions->publish(a);
  }
  qm::Node node;
  std::atomic<uint64_t> heard{0};
  uint64_t sent = 0;
  std::vector<std::shared_ptr<void>> subs;
  std::unique_ptr<qm::Publisher<qm::msg::Action>> actions;
};

// The secured transfer graph trains a short run while an unsecured participant listens on
// every topic and sends actions: it hears nothing, the sims take only their policy's actions.
// The same outsider hears an unsecured sim at once (the control).
TEST(SecuredGraph, TrainsWhileAnOutsiderNeitherHearsNorMovesIt) {
  const std::string dir = temp_dir("secured_graph");
  const int domain = qm::testing::private_domain();
  const std::string run = dir + "/run";
  {  // control: unsecured, the outsider hears the sim's robot state within seconds
    Outsider control(domain);
    auto s = std::make_unique<Child>(
        QAVATAR_SIM_NODE, with_params({"task:=door", "robot:=ur5e", "namespace:=ur5e"}), domain);
    EXPECT_TRUE(eventually([&] { return control.heard > 10; }, 20s)) << "the control heard nothing";
    s->signal(SIGINT);
    EXPECT_EQ(s->wait(30s), 0);
  }
  const std::string ks = make_keystore(dir, domain);
  Outsider outsider(domain);  // created before the variables: it stays unsecured
  SecuredChildren secured(ks);
  auto train_sim = sim("ur5e", 0, run, domain);
  auto eval_sim = sim("ur5e_eval", 100, run, domain, "evaluation");
  auto train_policy = policy("ur5e", "training", domain);
  auto eval_policy = policy("ur5e_eval", "deploy", domain);
  Child learner(QAVATAR_LEARNER_NODE,
                {"--params-file", learner_params(dir, 2000, 1000), "-p", "out:=" + run, "-p",
                 "learner.eval_namespace:=ur5e_eval", "--enclave", "/learner"},
                domain);
  Deadline deadline(learner, 240s);  // a hang fails with the learner's stats, not ctest's timeout
  std::atomic<bool> done{false};
  std::thread pusher([&] {
    while (!done) {
      outsider.push();
      std::this_thread::sleep_for(10ms);
    }
  });
  const std::string line = learner.read_until_containing("learner_node stats");
  deadline.disarm();
  done = true;
  pusher.join();
  ASSERT_EQ(learner.wait(120s), 0) << line;
  Stats l = parse_stats(line);
  std::vector<Stats> s;
  std::string all_stats = line;  // every node's closing line, for a run that fell short
  for (Child* c : {train_sim.get(), eval_sim.get(), train_policy.get(), eval_policy.get()})
    c->signal(SIGINT);
  for (Child* c : {train_sim.get(), eval_sim.get(), train_policy.get(), eval_policy.get()}) {
    const std::string stats = c->read_until_containing(" stats ");
    EXPECT_EQ(c->wait(30s), 0) << stats;
    s.push_back(parse_stats(stats));
    all_stats += "\n" + stats;
  }
  EXPECT_EQ(l.at("steps"), 2000u) << all_stats;
  EXPECT_EQ(l.at("inserted"), 2000u);
  EXPECT_EQ(l.at("evaluations"), 2u);
  for (const char* f : {"progress.csv", "checkpoints/latest", "best/eval.yaml"})
    EXPECT_TRUE(fs::exists(run + "/" + f)) << f;
  std::ifstream csv(run + "/progress.csv");
  size_t rows = 0;
  for (std::string row; std::getline(csv, row);) ++rows;
  EXPECT_EQ(rows, 1u + 4u);  // the header and a row every 500 steps
  EXPECT_GE(s[2].at("answered"), 200u) << "fewer than 200 observation/action pairs";
  EXPECT_GT(outsider.sent, 100u);
  EXPECT_EQ(outsider.heard.load(), 0u) << "a participant without a certificate heard the graph";
  for (const char* k :
       {"stale_actions", "rejected_actions", "wrong_env_actions", "other_publishers"})
    EXPECT_EQ(s[0].at(k), 0u) << k << ": the outsider's actions reached the sim";
}

// sim_node with Enforce and a bad enclave: exit 2, the file, the enclave and the reason.
TEST(SecuredGraph, RefusedEnclavesStopTheNodeWithTheirReason) {
  const std::string dir = temp_dir("secured_refused");
  const int domain = qm::testing::private_domain();
  const std::string ks = dir + "/keystore", other = dir + "/other";
  std::string out;
  ASSERT_EQ(qavatar({"security", "create-keystore", ks}, domain, &out), 0) << out;
  ASSERT_EQ(qavatar({"security", "create-keystore", other}, domain, &out), 0) << out;
  auto enclave = [&](const std::string& keystore, const std::string& e,
                     std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"security", "create-enclave", keystore, e};
    args.insert(args.end(), extra.begin(), extra.end());
    ASSERT_EQ(qavatar(args, domain, &out), 0) << out;
  };
  enclave(ks, "/altered");
  enclave(ks, "/expired", {"--not-before", "2020-01-01T00:00:00", "--days", "30"});
  enclave(ks, "/foreign");
  enclave(other, "/foreign");
  {  // permissions.p7s edited after signing: every topic allowed by default now
    const std::string p7s = ks + "/enclaves/altered/permissions.p7s";
    std::ifstream in(p7s);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t at = text.find("<default>DENY</default>");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 23, "<default>ALLOW</default>");
    std::ofstream(p7s) << text;
  }
  for (const char* f : {"cert.pem", "key.pem"})
    fs::copy_file(other + "/enclaves/foreign/" + f, ks + "/enclaves/foreign/" + f,
                  fs::copy_options::overwrite_existing);
  SecuredChildren secured(ks);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/altered", "permissions.p7s is refused: signature mismatch"},
      {"/expired", "cert.pem is refused: the certificate expired on Jan 31 00:00:00 2020"},
      {"/foreign", "cert.pem is refused: it is not signed by the CA of"},
      {"/missing", "identity_ca.cert.pem is missing"}};
  for (const auto& [e, reason] : cases) {
    Child node(QAVATAR_SIM_NODE, {"--enclave", e}, domain, /*merge_stderr=*/true);
    std::string text = node.read_all();
    EXPECT_EQ(node.wait(30s), 2) << text;
    EXPECT_NE(text.find("enclave " + e + ": "), std::string::npos) << text;
    EXPECT_NE(text.find(reason), std::string::npos) << text;
  }
}

// The command line's bad input: exit 2 and what is wrong (a policy's line, a name, a keystore).
TEST(SecuredGraph, TheSecurityCommandsRefuseBadInputWithExit2) {
  const std::string dir = temp_dir("secured_cli");
  const int domain = qm::testing::private_domain();
  const std::string ks = dir + "/keystore";
  std::string out;
  ASSERT_EQ(qavatar({"security", "create-keystore", ks}, domain, &out), 0) << out;
  ASSERT_EQ(qavatar({"security", "create-enclave", ks, "/arm"}, domain, &out), 0) << out;
  std::ofstream(dir + "/bad.xml") << "<policy>\n<enclaves>\n<enclave path=\"/arm\">\n"
                                     "<profiles><profile><topics publish=\"YES\">\n";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"security", "create-permission", ks, "/arm", dir + "/bad.xml"}, "bad.xml:"},
      {{"security", "create-enclave", ks, "arm"}, "does not start with /"},
      {{"security", "create-enclave", dir + "/nowhere", "/arm"}, "not a keystore"},
      {{"security", "create-keystore", ks}, "a keystore is there already"},
      {{"security", "create-enclave", ks, "/arm", "--days", "0"}, "--days"},
      {{"security", "rotate", ks}, "unknown subcommand 'rotate'"},
      {{"security", "list-enclaves"}, "takes 1 argument, not 0"}};
  for (const auto& [args, text] : cases) {
    EXPECT_EQ(qavatar(args, domain, &out), 2) << out;
    EXPECT_NE(out.find(text), std::string::npos) << out;
  }
  EXPECT_EQ(qavatar({"security", "list-enclaves", ks}, domain, &out), 0);
  EXPECT_EQ(out, "/arm\n");
  EXPECT_EQ(qavatar({"security", "check-enclave", ks, "/arm"}, domain, &out), 0) << out;
  EXPECT_NE(out.find("enclave /arm: valid (CN=/arm, until "), std::string::npos) << out;
}

// The participant properties of an enclave, for a plain Fast DDS participant (no qavatar
// checks in between: what Fast DDS itself enforces).
fdds::DomainParticipant* raw_participant(int domain, const std::string& keystore,
                                         const std::string& enclave) {
  fdds::DomainParticipantQos qos;
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.push_back(
      std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  for (const auto& [k, v] : qavatar_msgs::security::participant_properties(
           qavatar_msgs::security::EnclaveFiles::in(keystore, enclave)))
    qos.properties().properties().emplace_back(k, v);
  return fdds::DomainParticipantFactory::get_instance()->create_participant(domain, qos);
}

// A peer without a certificate is refused, counted and logged by the secured sim, and a peer
// with a valid certificate cannot write a topic its permissions lack: Fast DDS itself refuses
// the writer.
TEST(SecuredGraph, AnUnauthenticatedPeerIsCountedAndAPermittedPeerWritesOnlyItsTopics) {
  const std::string dir = temp_dir("secured_peers");
  const int domain = qm::testing::private_domain();
  const std::string ks = make_keystore(dir, domain);
  std::unique_ptr<Child> s;
  {
    SecuredChildren secured(ks);
    s = sim("ur5e", 0, dir + "/run", domain, "train", /*merge_stderr=*/true);
  }
  auto peer = std::make_unique<qm::Node>("unauthenticated", qm::NodeOptions{domain});
  std::atomic<bool> found{false};
  std::thread deadline([&] {  // never a hang: the sim is stopped after 30 s without the line
    for (int i = 0; i < 300 && !found; ++i) std::this_thread::sleep_for(100ms);
    if (!found) s->signal(SIGINT);
  });
  std::string seen;
  const std::string warn = s->read_until_containing("failed authentication", &seen);
  found = true;
  deadline.join();
  EXPECT_NE(warn.find("DDS-Security: participant"), std::string::npos) << seen;
  EXPECT_NE(warn.find("(1 so far)"), std::string::npos) << warn;
  peer.reset();

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* valid = raw_participant(domain, ks, "/ur5e/sim");
  ASSERT_NE(valid, nullptr);
  fdds::TypeSupport type(new qm::TypeSupportOf<qm::msg::Action>::PubSubType());
  type.register_type(valid);
  fdds::Topic* topic =
      valid->create_topic("rt/ur5e/action", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Publisher* pub = valid->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  ASSERT_NE(pub, nullptr);
  EXPECT_EQ(pub->create_datawriter(topic, fdds::DATAWRITER_QOS_DEFAULT), nullptr)
      << "the sim's enclave may not publish actions, yet Fast DDS let it";
  valid->delete_contained_entities();
  factory->delete_participant(valid);
  s->signal(SIGINT);
  const std::string stats = s->read_until_containing(" stats ");
  EXPECT_EQ(s->wait(30s), 0) << stats;
  ASSERT_FALSE(stats.empty());
  EXPECT_EQ(parse_stats(stats).at("stale_actions"), 0u);
}

// Every frame on the loopback interface while `body` runs (AF_PACKET; the tests run as root).
std::string capture_loopback(const std::function<void()>& body) {
  const int fd = socket(AF_PACKET, SOCK_DGRAM, htons(ETH_P_ALL));
  if (fd < 0) throw std::runtime_error("AF_PACKET socket: needs root (CAP_NET_RAW)");
  sockaddr_ll where{};
  where.sll_family = AF_PACKET;
  where.sll_protocol = htons(ETH_P_ALL);
  where.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
  if (bind(fd, reinterpret_cast<sockaddr*>(&where), sizeof where) != 0) {
    close(fd);
    throw std::runtime_error("cannot bind the capture to lo");
  }
  timeval tv{0, 100000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::atomic<bool> stop{false};
  std::string bytes;
  std::thread reader([&] {
    std::vector<char> frame(70000);
    while (!stop) {
      const ssize_t n = recv(fd, frame.data(), frame.size(), 0);
      if (n > 0) bytes.append(frame.data(), static_cast<size_t>(n));
    }
  });
  body();
  stop = true;
  reader.join();
  close(fd);
  return bytes;
}

// What goes over loopback UDP: the observation's floats, a random pattern per run, are in the
// capture with security off and never with it on, while `qavatar topic echo` (another
// process) receives them both times.
TEST(SecuredGraph, ObservationsOnTheWireAreEncrypted) {
  const std::string dir = temp_dir("secured_wire");
  const int domain = qm::testing::private_domain();
  const std::string ks = make_keystore(dir, domain);
  std::mt19937 rng(std::random_device{}());
  std::uniform_real_distribution<float> uniform(-1e6f, 1e6f);
  std::vector<float> pattern(12);
  for (float& v : pattern) v = uniform(rng);
  const std::string needle(reinterpret_cast<const char*>(pattern.data()),
                           pattern.size() * sizeof(float));
  auto exchange = [&](bool secure) {
    std::unique_ptr<SecuredChildren> env;
    if (secure) env = std::make_unique<SecuredChildren>(ks);
    qm::NodeOptions options{domain};
    options.enclave = "/ur5e/sim";
    qm::Node node("wire_sim", options);
    EXPECT_EQ(node.security().enabled, secure);
    auto pub =
        node.create_publisher<qm::msg::Observation>("/ur5e/observation", qm::Qos::reliable());
    size_t echoed = 0;
    const std::string bytes = capture_loopback([&] {
      // The CLI's enclave is /introspection (read-only) when security is on.
      Child echo(QAVATAR_CLI, {"topic", "echo", "/ur5e/observation", "-n", "3", "--wait", "20"},
                 domain, /*merge_stderr=*/true);
      std::atomic<bool> done{false};
      std::thread talker([&] {
        for (uint32_t i = 0; !done && i < 2000; ++i) {
          qm::msg::Observation o;
          o.step(i);
          o.values(pattern);
          pub->publish(o);
          std::this_thread::sleep_for(20ms);
        }
      });
      for (std::string l = echo.read_line(); !echo.at_end() || !l.empty(); l = echo.read_line())
        echoed += l == "---";
      done = true;
      talker.join();
      EXPECT_EQ(echo.wait(30s), 0);
    });
    EXPECT_EQ(echoed, 3u) << "the subscriber process did not receive the observations";
    if (secure) {  // `qavatar node` on the secured domain, as /introspection
      std::string nodes;
      EXPECT_EQ(qavatar({"node", "list", "--wait", "3"}, domain, &nodes), 0) << nodes;
      EXPECT_NE(nodes.find("wire_sim"), std::string::npos) << nodes;
    }
    EXPECT_GT(bytes.size(), 10000u);
    return bytes.find(needle) != std::string::npos;
  };
  EXPECT_TRUE(exchange(false)) << "the control: unsecured, the floats must be on the wire";
  EXPECT_FALSE(exchange(true)) << "secured, the observation's floats went over UDP in clear";
}

}  // namespace
