// `qavatar topic list|echo|hz`: the topics of the domain as DDS discovery sees them, and their
// samples printed or timed through our typed subscriptions (so the CLI's reader announces our
// layout hash like any node's).
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <iostream>
#include <memory>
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
    "         topic (default 2 s; a topic with subscribers only is taken after 1 s)\n"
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
  qm::Node node(kCliNodeName, qm::verbs::cli_node_options());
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

// What echo and hz share: the topic, how long to look for it, and what they found.
struct TopicTarget {
  std::string topic;
  double wait_s = 2.0;
  const qi::MessageType* type = nullptr;  // stays nullptr when Ctrl-C came during the wait
  qm::Qos qos;
};

// Consumes `--wait S` or the TOPIC argument; false for anything else.
bool target_argument(ArgCursor& args, const char* verb, TopicTarget* target) {
  std::string value;
  if (args.option("--wait", nullptr, &value)) {
    target->wait_s = qm::verbs::parse_seconds("--wait", value);
    return true;
  }
  if (args.peek()[0] == '-') return false;
  if (!target->topic.empty()) throw qm::verbs::unknown_argument(verb, args.peek());
  target->topic = args.next();
  return true;
}

void check_topic(const TopicTarget& target, const char* verb) {
  if (target.topic.empty()) {
    throw qm::ConfigError(std::string(verb) + " needs a TOPIC (e.g. /ur5e/observation)");
  }
  qm::dds_topic_name(target.topic);  // ConfigError naming what is wrong with the name
}

// The writers of `topic` discovery finds within `wait_s`, and its readers. A topic seen only
// through readers is taken 1 s later if no writer came meanwhile (its writers usually follow
// at once; a topic nobody publishes yet should not cost the whole wait). False on Ctrl-C.
bool discover(qm::Node& node, qm::ShutdownSignal& shutdown, const TopicTarget& target,
              std::vector<qm::GraphEndpoint>* writers, std::vector<qm::GraphEndpoint>* readers) {
  using Clock = std::chrono::steady_clock;
  Clock::time_point deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(target.wait_s));
  bool seen = false;
  while (true) {
    const qm::GraphSnapshot g = node.graph();
    *writers = qi::writers_on(g, target.topic);
    *readers = qi::readers_on(g, target.topic);
    if (!seen && !readers->empty()) {
      seen = true;
      deadline = std::min(deadline, Clock::now() + std::chrono::seconds(1));
    }
    if (!writers->empty() || Clock::now() >= deadline) break;
    if (shutdown.wait_for(std::chrono::milliseconds(50))) return false;
  }
  if (writers->empty()) return true;
  // Other writers of the topic usually come in the same burst; the QoS must fit them all.
  if (shutdown.wait_for(std::chrono::milliseconds(200))) return false;
  *writers = qi::writers_on(node.graph(), target.topic);
  return true;
}

// Our type among those announced on the topic; throws when there is none.
const qi::MessageType* pick_type(const std::vector<qm::GraphEndpoint>& endpoints,
                                 const std::string& topic, const char* verb) {
  std::set<std::string> types;
  for (const auto& e : endpoints) types.insert(e.type);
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
    std::cerr << verb << ": warning: " << topic << " carries " << types.size() << " types; showing "
              << type->ros_name << "\n";
  }
  return type;
}

// Fills the type and reader QoS of `target` from discovery (see --help). Throws
// std::runtime_error when the topic is not found or its type is not one of ours.
void resolve(qm::Node& node, qm::ShutdownSignal& shutdown, const char* verb, TopicTarget* target) {
  std::vector<qm::GraphEndpoint> writers, readers;
  if (!discover(node, shutdown, *target, &writers, &readers)) return;
  if (writers.empty() && readers.empty()) {
    std::ostringstream why;
    why << "topic '" << target->topic << "' not found on domain " << node.domain_id() << " after "
        << target->wait_s << " s (no publisher or subscriber; see 'qavatar topic list')";
    throw std::runtime_error(why.str());
  }
  const qi::MessageType* type = pick_type(writers.empty() ? readers : writers, target->topic, verb);
  for (const auto& w : writers) {
    if (w.type == type->dds_name && w.type_hash != type->type_hash) {
      std::cerr << verb << ": warning: a publisher of " << target->topic
                << " announces layout hash " << (w.type_hash.empty() ? "(none)" : w.type_hash)
                << ", this build's " << type->ros_name << " has " << type->type_hash
                << ": its samples are not shown (built from another msg/*.idl?)\n";
    }
  }
  if (writers.empty()) {
    std::cerr << verb << ": " << target->topic
              << " has no publisher yet; waiting for one (reliable, volatile)\n";
  }
  target->type = type;
  target->qos = qi::reader_qos_for(writers);
}

// The node a topic verb listens with, once the target's type is known; null when none came
// before a stop.
std::unique_ptr<qm::Node> listen_on(TopicTarget& target, const char* verb,
                                    qm::ShutdownSignal& shutdown) {
  check_topic(target, verb);
  auto node = std::make_unique<qm::Node>(kCliNodeName, qm::verbs::cli_node_options());
  resolve(*node, shutdown, verb, &target);
  if (target.type == nullptr) return nullptr;
  return node;
}

// Samples are printed on the listener thread (the callback's reference dies with it) and
// written to stdout from the main one, without the lock: a slow stdout (a pager) must not stall
// the DDS thread. Past kMaxPending unwritten samples the newest are dropped and counted.
class EchoInbox {
 public:
  explicit EchoInbox(size_t limit) : limit_(limit) {}
  // Listener thread: whether the next sample is to be shown (not past the limit, room left).
  bool admit() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (limit_ > 0 && accepted_ >= limit_) return false;  // not printed: it will not be shown
    if (pending_.size() >= kMaxPending) {
      ++dropped_;
      return false;
    }
    ++accepted_;
    return true;
  }
  void push(std::string text) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.push_back(std::move(text));
    arrived_.notify_one();
  }
  // Main thread: what arrived within 100 ms; `dropped`: how many were dropped so far.
  std::deque<std::string> take(uint64_t* dropped) {
    std::deque<std::string> batch;
    std::unique_lock<std::mutex> lock(mutex_);
    arrived_.wait_for(lock, std::chrono::milliseconds(100), [&] { return !pending_.empty(); });
    batch.swap(pending_);
    *dropped = dropped_;
    return batch;
  }

 private:
  static constexpr size_t kMaxPending = 1000;
  const size_t limit_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<std::string> pending_;
  size_t accepted_ = 0;
  uint64_t dropped_ = 0;
};

int echo(ArgCursor& args, qm::ShutdownSignal& shutdown) {
  const char* verb = "qavatar topic echo";
  TopicTarget target;
  size_t limit = 0;  // samples to print, 0: until Ctrl-C
  qi::PrintOptions options;
  std::string value;
  while (!args.done()) {
    if (args.flag("--once")) {
      limit = 1;
    } else if (args.option("-n", nullptr, &value)) {
      limit = qm::verbs::parse_count("-n", value, 1);
    } else if (args.option("--field-limit", nullptr, &value)) {
      options.field_limit = qm::verbs::parse_count("--field-limit", value, 0);
    } else if (!target_argument(args, verb, &target)) {
      throw qm::verbs::unknown_argument(verb, args.peek());
    }
  }
  const std::unique_ptr<qm::Node> node = listen_on(target, verb, shutdown);
  if (!node) return qm::kExitSuccess;
  EchoInbox inbox(limit);
  auto sub = target.type->subscribe(*node, target.topic, target.qos, [&](const qi::Sample& sample) {
    if (!inbox.admit()) return;
    std::ostringstream text;
    sample.print(text, options);
    inbox.push(text.str());
  });
  size_t printed = 0;
  uint64_t dropped_reported = 0;
  while (!shutdown.requested() && (limit == 0 || printed < limit)) {
    uint64_t dropped = 0;
    const std::deque<std::string> batch = inbox.take(&dropped);
    if (dropped > dropped_reported) {
      std::cerr << verb << ": output too slow, " << dropped - dropped_reported
                << " sample(s) not shown\n";
      dropped_reported = dropped;
    }
    for (const auto& text : batch) {
      std::cout << text << "---\n" << std::flush;
      ++printed;
    }
  }
  return qm::kExitSuccess;
}

int hz(ArgCursor& args, qm::ShutdownSignal& shutdown) {
  const char* verb = "qavatar topic hz";
  TopicTarget target;
  size_t window = 10000;
  std::string value;
  while (!args.done()) {
    if (args.option("--window", "-w", &value)) {
      window = qm::verbs::parse_count("--window", value, 1);
    } else if (!target_argument(args, verb, &target)) {
      throw qm::verbs::unknown_argument(verb, args.peek());
    }
  }
  const std::unique_ptr<qm::Node> node = listen_on(target, verb, shutdown);
  if (!node) return qm::kExitSuccess;

  std::mutex mutex;
  qi::RateWindow rates(window);
  const auto start = std::chrono::steady_clock::now();
  auto sub = target.type->subscribe(*node, target.topic, target.qos, [&](const qi::Sample&) {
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
