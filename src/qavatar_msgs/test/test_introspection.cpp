// The introspection library (printers, the type table, the graph summaries, the rate window)
// against hand-written values, and the `topic` / `node` verbs as separate processes against
// publishers in this process, each on a private domain.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "qavatar_msgs/introspection/graph.hpp"
#include "qavatar_msgs/introspection/message_types.hpp"
#include "qavatar_msgs/introspection/rate_window.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/serialization.hpp"
#include "qavatar_msgs/testing/child_process.hpp"

namespace qm = qavatar_msgs;
namespace qi = qavatar_msgs::introspection;
using namespace std::chrono_literals;

namespace {

const std::string kTopicVerb = QAVATAR_TOPIC_VERB;
const std::string kNodeVerb = QAVATAR_NODE_VERB;

template <typename T>
std::string yaml(const T& msg, const qi::PrintOptions& options = {}) {
  const qi::MessageType* type = qi::find_message_type(qm::TypeSupportOf<T>::kName);
  EXPECT_NE(type, nullptr);
  std::ostringstream out;
  EXPECT_EQ(type->print_payload(qm::serialize(msg), out, options), qm::DecodeStatus::kOk);
  return out.str();
}

qm::msg::Observation known_observation() {
  qm::msg::Observation o;
  o.stamp().sec(12);
  o.stamp().nanosec(500);
  o.env_id(3);
  o.session(77);
  o.episode(7);
  o.step(42);
  o.values({0.5f, -1.25f, 0.1f});
  o.evaluation(true);
  o.min_policy_version(9);
  return o;
}

const char* kKnownObservationYaml =
    "stamp:\n"
    "  sec: 12\n"
    "  nanosec: 500\n"
    "env_id: 3\n"
    "session: 77\n"
    "episode: 7\n"
    "step: 42\n"
    "values:\n"
    "- 0.5\n"
    "- -1.25\n"
    "- 0.1\n"
    "evaluation: true\n"
    "min_policy_version: 9\n";

TEST(Printer, KnownObservationPrintsAsRos2StyleYaml) {
  EXPECT_EQ(yaml(known_observation()), kKnownObservationYaml);
}

TEST(Printer, LongSequencesAreCutAtTheFieldLimitWithTheirLength) {
  qm::msg::Action a;
  std::vector<float> v;
  for (int i = 0; i < 20; ++i) v.push_back(static_cast<float>(i));
  a.values(v);
  qi::PrintOptions three;
  three.field_limit = 3;
  const std::string cut = yaml(a, three);
  EXPECT_NE(cut.find("values:\n- 0.0\n- 1.0\n- 2.0\n- '...'  # 20 elements, first 3 shown\n"
                     "policy_version: 0\n"),
            std::string::npos)
      << cut;
  qi::PrintOptions all;
  all.field_limit = 0;
  const std::string full = yaml(a, all);
  EXPECT_NE(full.find("- 19.0\npolicy_version"), std::string::npos) << full;
  EXPECT_EQ(full.find("'...'"), std::string::npos);
}

TEST(Printer, StringsArraysBooleansAndEmptySequences) {
  qm::msg::RobotState s;
  s.robot("ur5e");
  s.joint_names({"shoulder_pan_joint", "true", ""});
  s.position({1.5});
  s.eef_position({0.25, -0.5, 1.0});
  EXPECT_EQ(yaml(s),
            "stamp:\n  sec: 0\n  nanosec: 0\n"
            "robot: ur5e\n"
            "joint_names:\n- shoulder_pan_joint\n- 'true'\n- ''\n"
            "position:\n- 1.5\n"
            "velocity: []\n"
            "effort: []\n"
            "eef_position:\n- 0.25\n- -0.5\n- 1.0\n"
            "eef_orientation:\n- 0.0\n- 0.0\n- 0.0\n- 0.0\n"
            "gripper: []\n");
  qm::msg::Transition t;
  t.terminated(true);
  t.reward(-0.125f);
  const std::string text = yaml(t);
  EXPECT_NE(text.find("reward: -0.125\n"), std::string::npos) << text;
  EXPECT_NE(text.find("terminated: true\ntruncated: false\n"), std::string::npos) << text;
}

TEST(Printer, ScalarTextFollowsYaml) {
  EXPECT_EQ(qi::scalar_text(std::numeric_limits<double>::quiet_NaN()), ".nan");
  EXPECT_EQ(qi::scalar_text(-std::numeric_limits<float>::infinity()), "-.inf");
  EXPECT_EQ(qi::scalar_text(2.0), "2.0");
  EXPECT_EQ(qi::scalar_text(1e-7f), "1e-07");
  EXPECT_EQ(qi::scalar_text(std::string("a: b")), "'a: b'");
  EXPECT_EQ(qi::scalar_text(std::string("'x")), "'''x'");
  EXPECT_EQ(qi::scalar_text(std::string("12")), "'12'");
  EXPECT_EQ(qi::scalar_text(std::string("a\nb")), "\"a\\nb\"");
  EXPECT_EQ(qi::scalar_text(uint64_t{18446744073709551615u}), "18446744073709551615");
}

bool is_word(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

// The identifier that ends `text` (before an array bound "[3]" and spaces), or "".
std::string last_word(std::string text) {
  const size_t bracket = text.rfind('[');
  if (bracket != std::string::npos) text.resize(bracket);
  size_t end = text.size();
  while (end > 0 && std::isspace(static_cast<unsigned char>(text[end - 1])) != 0) --end;
  size_t start = end;
  while (start > 0 && is_word(text[start - 1])) --start;
  return text.substr(start, end - start);
}

// struct name -> field names in order, from every msg/*.idl (comments removed). A small hand
// parser for our IDL subset (std::regex draws -Wmaybe-uninitialized from GCC 12 in the
// sanitizer build).
std::map<std::string, std::vector<std::string>> idl_structs() {
  std::map<std::string, std::vector<std::string>> out;
  for (const auto& f : std::filesystem::directory_iterator(QAVATAR_MSG_DIR)) {
    if (f.path().extension() != ".idl") continue;
    std::ifstream in(f.path());
    std::string text, line;
    while (std::getline(in, line)) text += line.substr(0, line.find("//")) + "\n";
    for (size_t pos = text.find("struct"); pos != std::string::npos;
         pos = text.find("struct", pos + 1)) {
      if ((pos > 0 && is_word(text[pos - 1])) || is_word(text[pos + 6])) continue;
      const size_t open = text.find('{', pos);
      const size_t close = text.find('}', open);
      if (open == std::string::npos || close == std::string::npos) break;
      std::vector<std::string>& fields = out[last_word(text.substr(pos + 6, open - pos - 6))];
      std::stringstream body(text.substr(open + 1, close - open - 1));
      std::string member;
      while (std::getline(body, member, ';')) {
        const std::string name = last_word(member);
        if (!name.empty()) fields.push_back(name);
      }
    }
  }
  return out;
}

TEST(MessageTypes, EveryIdlTypeIsInTheTable) {
  const auto structs = idl_structs();
  ASSERT_GE(structs.size(), 8u);
  for (const auto& [name, fields] : structs) {
    EXPECT_NE(qi::find_message_type("qavatar_msgs::msg::dds_::" + name + "_"), nullptr)
        << name << " (msg/" << name << ".idl) has no entry in message_types()";
  }
  EXPECT_EQ(qi::message_types().size(), structs.size());
}

// A field added to an IDL and not to its printer fails here, naming both.
TEST(MessageTypes, EveryIdlFieldIsPrintedInIdlOrder) {
  for (const auto& [name, fields] : idl_structs()) {
    const qi::MessageType* type = qi::find_message_type("qavatar_msgs::msg::dds_::" + name + "_");
    ASSERT_NE(type, nullptr) << name;
    std::ostringstream out;
    ASSERT_EQ(type->print_payload(type->default_payload(), out, {}), qm::DecodeStatus::kOk);
    std::vector<std::string> printed;
    std::stringstream lines(out.str());
    std::string line;
    while (std::getline(lines, line)) {
      if (!line.empty() && line[0] != ' ' && line[0] != '-') {
        printed.push_back(line.substr(0, line.find(':')));
      }
    }
    EXPECT_EQ(printed, fields) << "msg/" << name
                               << ".idl and its printer in "
                                  "src/introspection/message_types.cpp differ";
  }
}

TEST(MessageTypes, RosTypeNames) {
  EXPECT_EQ(qi::ros_type_name("qavatar_msgs::msg::dds_::Observation_"),
            "qavatar_msgs/msg/Observation");
  EXPECT_EQ(qi::ros_type_name("PlainFastDdsType"), "PlainFastDdsType");
  EXPECT_EQ(qi::find_message_type("qavatar_msgs::msg::dds_::Nope_"), nullptr);
}

TEST(RateWindow, HandComputedStatistics) {
  qi::RateWindow w(10);
  EXPECT_FALSE(w.stats().has_value());
  for (double t : {0.0, 0.1, 0.3, 0.6}) w.add(t);
  auto s = w.stats();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->periods, 3u);
  EXPECT_NEAR(s->rate_hz, 5.0, 1e-9);  // mean period 0.2 s
  EXPECT_NEAR(s->min_s, 0.1, 1e-12);
  EXPECT_NEAR(s->max_s, 0.3, 1e-12);
  EXPECT_NEAR(s->std_dev_s, std::sqrt(0.02 / 3), 1e-12);
  qi::RateWindow two(2);  // keeps the last two periods: 0.2 and 0.3
  for (double t : {0.0, 0.1, 0.3, 0.6}) two.add(t);
  EXPECT_NEAR(two.stats()->rate_hz, 4.0, 1e-9);
  EXPECT_EQ(two.arrivals(), 4u);
}

qm::GraphEndpoint endpoint(const std::string& topic, const std::string& participant,
                           bool reliable = true, bool transient_local = false) {
  qm::GraphEndpoint e;
  e.topic = topic;
  e.type = "qavatar_msgs::msg::dds_::Observation_";
  e.participant = participant;
  e.reliable = reliable;
  e.transient_local = transient_local;
  return e;
}

TEST(Graph, ReaderQosMatchesEveryWriter) {
  using Q = qm::Qos;
  const auto q1 = qi::reader_qos_for({endpoint("rt/a", "p", true, true)});
  EXPECT_EQ(q1.reliability, Q::Reliability::kReliable);
  EXPECT_EQ(q1.durability, Q::Durability::kTransientLocal);
  const auto q2 = qi::reader_qos_for({endpoint("rt/a", "p", true, true), endpoint("rt/a", "q")});
  EXPECT_EQ(q2.reliability, Q::Reliability::kReliable);
  EXPECT_EQ(q2.durability, Q::Durability::kVolatile);
  const auto q3 = qi::reader_qos_for({endpoint("rt/a", "p", false)});
  EXPECT_EQ(q3.reliability, Q::Reliability::kBestEffort);
  EXPECT_EQ(qi::reader_qos_for({}).durability, Q::Durability::kVolatile);
}

TEST(Graph, TopicsAndNodeNamesFromASnapshot) {
  qm::GraphSnapshot g;
  g.participants = {{"p1", "sim_node"},
                    {"p2", "policy_node"},
                    {"p3", "_qavatar_cli"},
                    {"p4", "idle"},
                    {"p5", "learner_node"}};
  g.writers = {endpoint("rt/ur5e/observation", "p1"), endpoint("rt/ur5e/robot_state", "p1"),
               endpoint("rt/ur5e/action", "p2"),      endpoint("rt/qavatar/policy", "p5"),
               endpoint("rt/qavatar/status", "p5"),   endpoint("foreign_topic", "p4")};
  g.readers = {endpoint("rt/ur5e/action", "p1"), endpoint("rt/ur5e/observation", "p2"),
               endpoint("rt/ur5e/observation", "p3")};
  EXPECT_EQ(qi::node_names(g, false),
            (std::vector<std::string>{"/idle", "/qavatar/learner_node", "/ur5e/policy_node",
                                      "/ur5e/sim_node"}));
  EXPECT_EQ(qi::node_names(g, true).size(), 5u);
  const auto topics = qi::summarize_topics(g);
  ASSERT_EQ(topics.size(), 5u);  // foreign_topic has no ROS 2 name
  EXPECT_EQ(topics[3].name, "/ur5e/observation");
  EXPECT_EQ(topics[3].publishers, 1u);
  EXPECT_EQ(topics[3].subscribers, 2u);
  EXPECT_EQ(topics[3].types, std::vector<std::string>{"qavatar_msgs::msg::dds_::Observation_"});
}

// --- the verbs as processes -----------------------------------------------------------------

struct VerbRun {
  int exit_code = -1;
  std::vector<std::string> lines;
  std::string text() const {
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
  }
};

// Runs a verb to its end (killed after `timeout`), collecting its stdout (and stderr if asked).
VerbRun run_verb(const std::string& exe, const std::vector<std::string>& args, int domain,
                 bool merge_stderr = true, std::chrono::duration<double> timeout = 25s) {
  qm::testing::Child child(exe, args, domain, merge_stderr);
  std::atomic<bool> finished{false};
  std::thread watchdog([&] {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!finished && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(20ms);
    if (!finished) child.signal(SIGKILL);
  });
  VerbRun r;
  while (true) {
    std::string line = child.read_line();
    if (line.empty() && child.at_end()) break;
    r.lines.push_back(line);
  }
  finished = true;
  watchdog.join();
  r.exit_code = child.wait(10s);
  return r;
}

bool has_line(const VerbRun& r, const std::function<bool(const std::string&)>& pred) {
  for (const auto& l : r.lines) {
    if (pred(l)) return true;
  }
  return false;
}

// A discovery snapshot can miss a participant whose first announcements were lost on a loaded
// machine (the next comes up to 3 s later); a listing is retried a few times before it counts
// as wrong.
VerbRun run_until(const std::string& exe, const std::vector<std::string>& args, int domain,
                  const std::function<bool(const VerbRun&)>& good, int attempts = 4) {
  VerbRun r;
  for (int i = 0; i < attempts; ++i) {
    r = run_verb(exe, args, domain, false);
    if (good(r)) break;
  }
  return r;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// Publishes on a private domain from a thread of this process, at a fixed rate until destroyed.
class RatePublisher {
 public:
  RatePublisher(int domain, const std::string& node_name, double rate_hz)
      : node_(node_name, {domain, ""}), period_(1.0 / rate_hz) {}
  ~RatePublisher() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  qm::Node& node() { return node_; }
  // Starts the thread, which publishes `sample` with `writer` once per period (sleep_until, so
  // a late period is caught up and the average rate holds on a loaded machine). The thread owns
  // both: a test's locals, destroyed before this object, must not be what it publishes with.
  template <class T>
  void start(std::unique_ptr<qm::Publisher<T>> writer, T sample) {
    thread_ = std::thread([this, w = std::move(writer), sample = std::move(sample)] {
      auto next = std::chrono::steady_clock::now();
      while (!stop_) {
        w->publish(sample);
        next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period_);
        std::this_thread::sleep_until(next);
      }
    });
  }

 private:
  qm::Node node_;
  std::chrono::duration<double> period_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(TopicVerb, ListShowsTopicsWithTypesAndCounts) {
  const int domain = qm::testing::private_domain(1);
  RatePublisher pub(domain, "introspection_probe", 20);
  auto obs =
      pub.node().create_publisher<qm::msg::Observation>("/probe/observation", qm::Qos::reliable());
  auto act = pub.node().create_subscription<qm::msg::Action>("/probe/action", qm::Qos::reliable(),
                                                             [](const qm::msg::Action&) {});
  auto both_listed = [](const VerbRun& r) {
    return has_line(r,
                    [](const std::string& l) {
                      return l.rfind("/probe/observation ", 0) == 0 &&
                             contains(l, "[qavatar_msgs/msg/Observation]") &&
                             contains(l, "1 publisher, 0 subscribers");
                    }) &&
           has_line(r, [](const std::string& l) {
             return l.rfind("/probe/action ", 0) == 0 && contains(l, "[qavatar_msgs/msg/Action]") &&
                    contains(l, "0 publishers, 1 subscriber");
           });
  };
  const VerbRun r = run_until(kTopicVerb, {"list", "-t", "--wait", "2"}, domain, both_listed);
  EXPECT_EQ(r.exit_code, 0) << r.text();
  EXPECT_TRUE(both_listed(r)) << r.text();
  const VerbRun plain =
      run_until(kTopicVerb, {"list", "--wait", "2"}, domain,
                [](const VerbRun& r) { return contains(r.text(), "/probe/observation "); });
  EXPECT_EQ(plain.exit_code, 0);
  EXPECT_TRUE(contains(plain.text(), "/probe/observation ")) << plain.text();
  EXPECT_FALSE(contains(plain.text(), "[qavatar_msgs/msg/")) << plain.text();
}

TEST(TopicVerb, EchoOncePrintsTheFieldsOfAKnownSample) {
  const int domain = qm::testing::private_domain(2);
  RatePublisher pub(domain, "introspection_probe", 50);
  auto obs =
      pub.node().create_publisher<qm::msg::Observation>("/probe/observation", qm::Qos::reliable());
  const auto sample = known_observation();
  pub.start(std::move(obs), sample);
  const VerbRun r = run_verb(kTopicVerb, {"echo", "/probe/observation", "--once", "--wait", "15"},
                             domain, /*merge_stderr=*/false);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.text(), std::string(kKnownObservationYaml) + "---\n");
  const VerbRun three = run_verb(
      kTopicVerb, {"echo", "/probe/observation", "-n", "3", "--wait", "15"}, domain, false);
  EXPECT_EQ(three.exit_code, 0);
  EXPECT_EQ(std::count(three.lines.begin(), three.lines.end(), "---"), 3) << three.text();
}

TEST(TopicVerb, EchoMatchesBestEffortAndLatchedPublishers) {
  const int domain = qm::testing::private_domain(3);
  RatePublisher pub(domain, "introspection_probe", 50);
  auto state = pub.node().create_publisher<qm::msg::RobotState>("/probe/robot_state",
                                                                qm::Qos::sensor_data());
  qm::msg::RobotState s;
  s.robot("ur5e");
  s.joint_names({"shoulder_pan_joint"});
  pub.start(std::move(state), s);
  // Published once, before the echo starts: only a transient-local reader gets it.
  auto policy =
      pub.node().create_publisher<qm::msg::PolicyWeights>("/qavatar/policy", qm::Qos::latched());
  qm::msg::PolicyWeights w;
  w.version(7);
  w.architecture("tanh_gaussian_mlp_relu");
  w.values(std::vector<float>(1000, 0.5f));
  ASSERT_TRUE(policy->publish(w));

  const VerbRun rs =
      run_verb(kTopicVerb, {"echo", "/probe/robot_state", "--once", "--wait", "15"}, domain, false);
  EXPECT_EQ(rs.exit_code, 0);
  EXPECT_TRUE(contains(rs.text(), "robot: ur5e\njoint_names:\n- shoulder_pan_joint\n"))
      << rs.text();
  const VerbRun pw =
      run_verb(kTopicVerb, {"echo", "/qavatar/policy", "--once", "--wait", "15"}, domain, false);
  EXPECT_EQ(pw.exit_code, 0);
  EXPECT_TRUE(contains(pw.text(), "version: 7\narchitecture: tanh_gaussian_mlp_relu\n"))
      << pw.text();
  EXPECT_TRUE(contains(pw.text(), "- '...'  # 1000 elements, first 16 shown\n---\n")) << pw.text();
  const VerbRun pw2 = run_verb(
      kTopicVerb, {"echo", "/qavatar/policy", "--once", "--field-limit", "2", "--wait", "15"},
      domain, false);
  EXPECT_TRUE(contains(pw2.text(), "values:\n- 0.5\n- 0.5\n- '...'  # 1000 elements, first 2"))
      << pw2.text();
}

TEST(TopicVerb, HzReportsTheRateOfA50HzPublisherAndStopsOnCtrlC) {
  const int domain = qm::testing::private_domain(4);
  RatePublisher pub(domain, "introspection_probe", 50);
  auto obs =
      pub.node().create_publisher<qm::msg::Observation>("/probe/observation", qm::Qos::reliable());
  const auto sample = known_observation();
  pub.start(std::move(obs), sample);
  qm::testing::Child hz(kTopicVerb, {"hz", "/probe/observation", "--window", "50", "--wait", "15"},
                        domain);
  std::vector<double> rates;
  std::string window_line;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (rates.size() < 3 && std::chrono::steady_clock::now() < deadline) {
    const std::string line = hz.read_line();
    if (line.empty() && hz.at_end()) break;
    if (line.rfind("average rate: ", 0) == 0) {
      rates.push_back(std::stod(line.substr(14)));
      window_line = hz.read_line();
    }
  }
  hz.signal(SIGINT);
  EXPECT_EQ(hz.wait(10s), 0);
  ASSERT_EQ(rates.size(), 3u);
  // The last one is over a full window of 50 periods; generous bounds for a loaded machine.
  EXPECT_GT(rates.back(), 30.0);
  EXPECT_LT(rates.back(), 70.0);
  EXPECT_TRUE(contains(window_line, "min: ") && contains(window_line, "max: ") &&
              contains(window_line, "std dev: ") && contains(window_line, "window: "))
      << window_line;
}

// A plain Fast DDS publisher of Observation's bytes on /probe/observation. By default as one
// built from another version of Observation.idl (our type name, another layout hash); with
// `type_name`, as a foreign type.
class OtherLayoutPublisher {
 public:
  explicit OtherLayoutPublisher(int domain, const std::string& type_name = "") {
    namespace fdds = eprosima::fastdds::dds;
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    participant_ = factory->create_participant(domain, factory->get_default_participant_qos());
    auto* wire = new qm::detail::WireType<qm::msg::Observation>();
    if (!type_name.empty()) wire->setName(type_name.c_str());
    fdds::TypeSupport type(wire);
    type.register_type(participant_);
    auto* topic = participant_->create_topic("rt/probe/observation", type.get_type_name(),
                                             fdds::TOPIC_QOS_DEFAULT);
    auto* publisher = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    fdds::DataWriterQos qos = publisher->get_default_datawriter_qos();
    const std::string user_data = qm::type_hash_user_data("0123456789abcdef0123456789abcdef");
    qos.user_data().data_vec(std::vector<uint8_t>(user_data.begin(), user_data.end()));
    writer_ = publisher->create_datawriter(topic, qos);
  }
  ~OtherLayoutPublisher() {
    participant_->delete_contained_entities();
    eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->delete_participant(
        participant_);
  }
  bool ok() const { return writer_ != nullptr; }
  void publish(qm::msg::Observation o) { writer_->write(&o); }

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

TEST(TopicVerb, EchoWarnsAboutAPublisherOfAnotherLayoutAndShowsNoneOfItsSamples) {
  const int domain = qm::testing::private_domain(7);
  OtherLayoutPublisher other(domain);
  ASSERT_TRUE(other.ok());
  std::atomic<bool> stop{false};
  std::thread publishing([&] {
    while (!stop) {
      other.publish(known_observation());
      std::this_thread::sleep_for(20ms);
    }
  });
  qm::testing::Child echo(kTopicVerb, {"echo", "/probe/observation", "--wait", "15"}, domain,
                          /*merge_stderr=*/true);
  std::vector<std::string> lines;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  bool warned = false;
  while (!warned && std::chrono::steady_clock::now() < deadline) {
    const std::string line = echo.read_line();
    if (line.empty() && echo.at_end()) break;
    lines.push_back(line);
    warned = contains(line, "announces layout hash 0123456789abcdef0123456789abcdef") &&
             contains(line, qm::TypeSupportOf<qm::msg::Observation>::kTypeHash);
  }
  EXPECT_TRUE(warned);
  std::this_thread::sleep_for(500ms);  // samples arrive meanwhile; none may be printed
  echo.signal(SIGINT);
  while (true) {
    const std::string line = echo.read_line();
    if (line.empty() && echo.at_end()) break;
    lines.push_back(line);
  }
  EXPECT_EQ(echo.wait(10s), 0);
  stop = true;
  publishing.join();
  for (const auto& l : lines) EXPECT_NE(l, "---") << "a sample of the other layout was printed";
}

TEST(TopicVerb, EchoOfAForeignTypeIsAnErrorNamingTheType) {
  const int domain = qm::testing::private_domain(8);
  OtherLayoutPublisher foreign(domain, "vendor::msg::dds_::Pose_");
  ASSERT_TRUE(foreign.ok());
  const VerbRun r = run_verb(kTopicVerb, {"echo", "/probe/observation", "--wait", "15"}, domain);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.text(), "has type vendor/msg/Pose, which qavatar topic cannot decode"))
      << r.text();
}

TEST(TopicVerb, EchoOfATopicWithOnlySubscribersWaitsForItsFirstPublisher) {
  const int domain = qm::testing::private_domain(9);
  qm::Node sim("probe_sim", {domain, ""});
  auto actions = sim.create_subscription<qm::msg::Action>("/probe/action", qm::Qos::reliable(),
                                                          [](const qm::msg::Action&) {});
  qm::testing::Child echo(kTopicVerb, {"echo", "/probe/action", "--once", "--wait", "15"}, domain,
                          /*merge_stderr=*/true);
  std::vector<std::string> lines;
  bool waiting = false;
  while (!waiting) {
    const std::string line = echo.read_line();
    if (line.empty() && echo.at_end()) break;
    waiting = contains(line, "/probe/action has no publisher yet");
  }
  ASSERT_TRUE(waiting);
  RatePublisher policy(domain, "probe_policy", 50);
  auto pub = policy.node().create_publisher<qm::msg::Action>("/probe/action", qm::Qos::reliable());
  qm::msg::Action a;
  a.policy_version(5);
  policy.start(std::move(pub), a);
  while (true) {
    const std::string line = echo.read_line();
    if (line.empty() && echo.at_end()) break;
    lines.push_back(line);
  }
  EXPECT_EQ(echo.wait(10s), 0);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[lines.size() - 2], "policy_version: 5");
  EXPECT_EQ(lines.back(), "---");
}

TEST(NodeVerb, ListShowsParticipantNamesWithTheirNamespaceSorted) {
  const int domain = qm::testing::private_domain(5);
  qm::Node b("probe_b", {domain, ""});
  qm::Node a("probe_a", {domain, ""});
  auto obs = b.create_publisher<qm::msg::Observation>("/probe/observation", qm::Qos::reliable());
  const std::vector<std::string> expected = {"/probe/probe_b", "/probe_a"};
  const VerbRun r = run_until(kNodeVerb, {"list", "--wait", "2"}, domain,
                              [&](const VerbRun& r) { return r.lines == expected; });
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.lines, expected) << r.text();
}

TEST(Verbs, UnknownTopicAndBadArgumentsAreErrorsNamingWhatIsWrong) {
  const int domain = qm::testing::private_domain(6);
  const VerbRun unknown = run_verb(kTopicVerb, {"echo", "/no/such/topic", "--wait", "0.5"}, domain);
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_TRUE(contains(unknown.text(), "'/no/such/topic' not found")) << unknown.text();
  const VerbRun hz_unknown =
      run_verb(kTopicVerb, {"hz", "/no/such/topic", "--wait", "0.5"}, domain);
  EXPECT_EQ(hz_unknown.exit_code, 1);
  const VerbRun invalid = run_verb(kTopicVerb, {"echo", "no_slash"}, domain);
  EXPECT_EQ(invalid.exit_code, 2);
  EXPECT_TRUE(contains(invalid.text(), "invalid topic name 'no_slash'")) << invalid.text();
  const VerbRun wait = run_verb(kTopicVerb, {"list", "--wait", "soon"}, domain);
  EXPECT_EQ(wait.exit_code, 2);
  EXPECT_TRUE(contains(wait.text(), "--wait 'soon'")) << wait.text();
  const VerbRun count = run_verb(kTopicVerb, {"echo", "/a", "-n", "0"}, domain);
  EXPECT_EQ(count.exit_code, 2);
  EXPECT_TRUE(contains(count.text(), "-n '0'")) << count.text();
  EXPECT_EQ(run_verb(kTopicVerb, {"echo"}, domain).exit_code, 2);
  EXPECT_EQ(run_verb(kTopicVerb, {"frobnicate"}, domain).exit_code, 2);
  EXPECT_EQ(run_verb(kTopicVerb, {}, domain).exit_code, 2);
  const VerbRun extra = run_verb(kNodeVerb, {"list", "--bogus"}, domain);
  EXPECT_EQ(extra.exit_code, 2);
  EXPECT_TRUE(contains(extra.text(), "'--bogus'")) << extra.text();
  EXPECT_EQ(run_verb(kTopicVerb, {"--help"}, domain).exit_code, 0);
  EXPECT_EQ(run_verb(kTopicVerb, {"echo", "--help"}, domain).exit_code, 0);
  EXPECT_EQ(run_verb(kNodeVerb, {"--help"}, domain).exit_code, 0);
  EXPECT_EQ(run_verb(kTopicVerb, {"list", "--wait", "0"}, 233).exit_code, 2);  // ROS_DOMAIN_ID
}

}  // namespace
