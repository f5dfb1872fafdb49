// `qavatar topic list|echo|hz`: the topics of the domain as DDS discovery sees them, and their
// samples printed or timed through our typed subscriptions (so the CLI's reader announces our
// layout hash like any node's).
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "cli.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/introspection/graph.hpp"
#include "qavatar_msgs/introspection/message_types.hpp"
#include "qavatar_msgs/introspection/rate_window.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/shutdown.hpp"

namespace qm = qavatar_msgs;
namespace qi = qavatar_msgs::introspection;
using qavatar_msgs::verbs::ArgCursor;
using qavatar_msgs::verbs::kCliNodeName;

namespace {

const char* kUsage =
    "usage: qavatar topic list [-t] [--wait S]\n"
    "       qavatar topic echo TOPIC [--once] [-n N] [--field-limit K] [--wait S]\n"
    "       qavatar topic hz TOPIC [--window N] [--wait S]\n"
    "\n"
    "Topics of the DDS domain given by ROS_DOMAIN_ID (default 0), with ROS 2 names.\n"
    "  list   every topic seen by discovery, with its publisher and subscriber counts\n"
    "         -t: with its type; --wait S: discovery period first (default 2 s)\n"
    "  echo   prints each sample as YAML, '---' after each. The type and the QoS (reliable or\n"
    "         best effort, volatile or transient local) follow the topic's publishers.\n"
    "         --once: the first sample only; -n N: the first N; --field-limit K: elements\n"
    "         shown per sequence (default 16, 0: all); --wait S: how long to look for the\n"
    "         topic (default 2 s)\n"
    "  hz     the receive rate over the last N periods (--window, default 10000): average\n"
    "         rate, min, max and standard deviation of the periods, every second\n"
    "Ctrl-C stops echo and hz. Exit codes: 0 success, 1 runtime failure (e.g. the topic is not\n"
    "found), 2 usage error (e.g. an invalid topic name).\n";

// Waits `seconds`; false when Ctrl-C came first.
bool wait_discovery(qm::ShutdownSignal& shutdown, double seconds) {
  return !shutdown.wait_for(std::chrono::duration<double>(seconds));
}

std::string plural(size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

int list(ArgCursor& args, qm::ShutdownSignal& shutdown) {
  bool show_types = false;
  double wait_s = 2.0;
  std::string value;
  while (!args.done()) {
    if (args.flag("-t") || args.flag("--show-types")) {
      show_types = true;
    } else if (args.option("--wait", nullptr, &value)) {
      wait_s = qm::verbs::parse_seconds("--wait", value);
    } else {
      throw qm::verbs::unknown_argument("qavatar topic list", args.peek());
    }
  }
  qm::Node node(kCliNodeName);
  if (!wait_discovery(shutdown, wait_s)) return qm::kExitSuccess;
  const auto topics = qi::summarize_topics(node.graph());
  auto type_text = [](const qi::TopicSummary& t) {
    std::string s = "[";
    for (size_t i = 0; i < t.types.size(); ++i) {
      s += (i > 0 ? ", " : "") + qi::ros_type_name(t.types[i]);
    }
    return s + "]";
  };
  size_t name_width = 0, type_width = 0;
  for (const auto& t : topics) {
    name_width = std::max(name_width, t.name.size());
    type_width = std::max(type_width, type_text(t).size());
  }
  for (const auto& t : topics) {
    std::cout << t.name << std::string(name_width - t.name.size() + 2, ' ');
    if (show_types) {
      const std::string type = type_text(t);
      std::cout << type << std::string(type_width - type.size() + 2, ' ');
    }
    std::cout << plural(t.publishers, "publisher") << ", " << plural(t.subscribers, "subscriber")
              << "\n";
  }
  return qm::kExitSuccess;
}

struct Resolved {
  const qi::MessageType* type = nullptr;  // nullptr: Ctrl-C during the wait
  qm::Qos qos;
};

// The type and reader QoS for `topic`, from the writers discovery finds within `wait_s` (or,
// without writers, from its readers). Throws std::runtime_error when the topic is not found or
// its type is not one of ours.
Resolved resolve(qm::Node& node, qm::ShutdownSignal& shutdown, const std::string& topic,
                 double wait_s, const char* verb) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  std::vector<qm::GraphEndpoint> writers, readers;
  while (true) {
    const qm::GraphSnapshot g = node.graph();
    writers = qi::writers_on(g, topic);
    readers = qi::readers_on(g, topic);
    if (!writers.empty() || std::chrono::steady_clock::now() >= deadline) break;
    if (shutdown.wait_for(std::chrono::milliseconds(50))) return {};
  }
  if (!writers.empty()) {
    // Other writers of the topic are usually discovered in the same burst; let them arrive so
    // the QoS fits all of them.
    if (shutdown.wait_for(std::chrono::milliseconds(200))) return {};
    writers = qi::writers_on(node.graph(), topic);
  }
  const auto& typed = writers.empty() ? readers : writers;
  if (typed.empty()) {
    std::ostringstream why;
    why << "topic '" << topic << "' not found on domain " << node.domain_id() << " after " << wait_s
        << " s (no publisher or subscriber; see 'qavatar topic list')";
    throw std::runtime_error(why.str());
  }
  std::set<std::string> types;
  for (const auto& e : typed) types.insert(e.type);
  const qi::MessageType* type = nullptr;
  for (const auto& t : types) {
    if (type == nullptr) type = qi::find_message_type(t);
  }
  if (type == nullptr) {
    std::string known;
    for (const auto& t : qi::message_types()) known += (known.empty() ? "" : ", ") + t.ros_name;
    throw std::runtime_error("topic '" + topic + "' has type " + qi::ros_type_name(*types.begin()) +
                             ", which qavatar topic cannot decode (known: " + known + ")");
  }
  if (types.size() > 1) {
    std::cerr << "qavatar topic " << verb << ": warning: " << topic << " carries " << types.size()
              << " types; showing " << type->ros_name << "\n";
  }
  for (const auto& w : writers) {
    if (w.type == type->dds_name && w.type_hash != type->type_hash) {
      std::cerr << "qavatar topic " << verb << ": warning: a publisher of " << topic
                << " announces layout hash " << (w.type_hash.empty() ? "(none)" : w.type_hash)
                << ", this build's " << type->ros_name << " has " << type->type_hash
                << ": its samples are not shown (built from another msg/*.idl?)\n";
    }
  }
  Resolved r;
  r.type = type;
  r.qos = qi::reader_qos_for(writers);
  if (writers.empty()) {
    std::cerr << "qavatar topic " << verb << ": " << topic
              << " has no publisher yet; waiting for one (reliable, volatile)\n";
  }
  return r;
}

int echo(ArgCursor& args, qm::ShutdownSignal& shutdown) {
  std::string topic;
  size_t limit = 0;  // samples to print, 0: until Ctrl-C
  double wait_s = 2.0;
  qi::PrintOptions options;
  std::string value;
  while (!args.done()) {
    if (args.flag("--once")) {
      limit = 1;
    } else if (args.option("-n", nullptr, &value)) {
      limit = qm::verbs::parse_count("-n", value, 1);
    } else if (args.option("--field-limit", nullptr, &value)) {
      options.field_limit = qm::verbs::parse_count("--field-limit", value, 0);
    } else if (args.option("--wait", nullptr, &value)) {
      wait_s = qm::verbs::parse_seconds("--wait", value);
    } else if (args.peek()[0] == '-' || !topic.empty()) {
      throw qm::verbs::unknown_argument("qavatar topic echo", args.peek());
    } else {
      topic = args.next();
    }
  }
  if (topic.empty())
    throw qm::ConfigError("qavatar topic echo needs a TOPIC (e.g. /ur5e/observation)");
  qm::dds_topic_name(topic);  // ConfigError naming what is wrong with it
  qm::Node node(kCliNodeName);
  const Resolved r = resolve(node, shutdown, topic, wait_s, "echo");
  if (r.type == nullptr) return qm::kExitSuccess;

  // Samples are printed on the listener thread (the callback's reference dies with it) and
  // written to stdout from this one, which also stops after `limit`.
  std::mutex mutex;
  std::condition_variable arrived;
  std::deque<std::string> pending;
  size_t accepted = 0;
  auto sub = r.type->subscribe(node, topic, r.qos, [&](const qi::Sample& sample) {
    std::ostringstream text;
    sample.print(text, options);
    std::lock_guard<std::mutex> lock(mutex);
    if (limit > 0 && accepted >= limit) return;
    ++accepted;
    pending.push_back(text.str());
    arrived.notify_one();
  });
  size_t printed = 0;
  while (!shutdown.requested() && (limit == 0 || printed < limit)) {
    std::unique_lock<std::mutex> lock(mutex);
    arrived.wait_for(lock, std::chrono::milliseconds(100), [&] { return !pending.empty(); });
    while (!pending.empty()) {
      std::cout << pending.front() << "---\n" << std::flush;
      pending.pop_front();
      ++printed;
    }
  }
  return qm::kExitSuccess;
}

int hz(ArgCursor& args, qm::ShutdownSignal& shutdown) {
  std::string topic;
  size_t window = 10000;
  double wait_s = 2.0;
  std::string value;
  while (!args.done()) {
    if (args.option("--window", "-w", &value)) {
      window = qm::verbs::parse_count("--window", value, 1);
    } else if (args.option("--wait", nullptr, &value)) {
      wait_s = qm::verbs::parse_seconds("--wait", value);
    } else if (args.peek()[0] == '-' || !topic.empty()) {
      throw qm::verbs::unknown_argument("qavatar topic hz", args.peek());
    } else {
      topic = args.next();
    }
  }
  if (topic.empty())
    throw qm::ConfigError("qavatar topic hz needs a TOPIC (e.g. /ur5e/observation)");
  qm::dds_topic_name(topic);
  qm::Node node(kCliNodeName);
  const Resolved r = resolve(node, shutdown, topic, wait_s, "hz");
  if (r.type == nullptr) return qm::kExitSuccess;

  std::mutex mutex;
  qi::RateWindow rates(window);
  const auto start = std::chrono::steady_clock::now();
  auto sub = r.type->subscribe(node, topic, r.qos, [&](const qi::Sample&) {
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::lock_guard<std::mutex> lock(mutex);
    rates.add(t);
  });
  uint64_t last_arrivals = 0;
  while (!shutdown.wait_for(std::chrono::seconds(1))) {
    std::optional<qi::RateWindow::Stats> s;
    uint64_t arrivals = 0;
    {
      std::lock_guard<std::mutex> lock(mutex);
      s = rates.stats();
      arrivals = rates.arrivals();
    }
    if (!s) continue;
    if (arrivals == last_arrivals) {
      std::printf("no new messages\n");
    } else {
      std::printf("average rate: %.3f\n\tmin: %.3fs max: %.3fs std dev: %.5fs window: %zu\n",
                  s->rate_hz, s->min_s, s->max_s, s->std_dev_s, s->periods + 1);
    }
    std::fflush(stdout);
    last_arrivals = arrivals;
  }
  return qm::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar topic", [&] {
    const std::string sub = argc > 1 ? argv[1] : "";
    if (sub == "-h" || sub == "--help" || sub == "help") {
      std::cout << kUsage;
      return qm::kExitSuccess;
    }
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return qm::kExitSuccess;
      }
    }
    ArgCursor args(argc, argv, 2);
    qm::ShutdownSignal shutdown;
    if (sub == "list") return list(args, shutdown);
    if (sub == "echo") return echo(args, shutdown);
    if (sub == "hz") return hz(args, shutdown);
    if (sub.empty()) throw qm::ConfigError("missing subcommand (list, echo or hz; see --help)");
    throw qm::ConfigError("unknown subcommand '" + sub + "' (known: list, echo, hz)");
  });
}
