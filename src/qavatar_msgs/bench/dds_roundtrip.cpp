// Observation -> Action round trip between two processes, over our runtime and, in the same
// run, over plain Fast DDS code with the same QoS (reliable, keep last 10, volatile), so the
// runtime's overhead is a ratio. Prints one JSON object per measurement.
//
//   bench_dds_roundtrip [--count N]     measure (spawns itself as the echo process)
//   bench_dds_roundtrip --echo runtime|plain   (internal) answer each Observation with an Action
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/shutdown.hpp"

namespace qm = qavatar_msgs;
namespace fdds = eprosima::fastdds::dds;
using qm::msg::Action;
using qm::msg::Observation;
using namespace std::chrono_literals;

extern char** environ;

namespace {

constexpr size_t kObsDim = 51;  // UR5e Door
constexpr size_t kActDim = 7;
const char* kObsTopic = "/bench/observation";
const char* kActTopic = "/bench/action";

Action answer(const Observation& o) {
  Action a;
  a.env_id(o.env_id());
  a.episode(o.episode());
  a.step(o.step());
  a.values(std::vector<float>(kActDim, 0.1f));
  return a;
}

// Waits for the Action answering step `step`.
struct Mailbox {
  std::mutex mutex;
  std::condition_variable cv;
  int64_t last = -1;
  void put(uint32_t step) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      last = step;
    }
    cv.notify_one();
  }
  bool wait(uint32_t step) {
    std::unique_lock<std::mutex> lock(mutex);
    return cv.wait_for(lock, 5s, [&] { return last == static_cast<int64_t>(step); });
  }
};

// ---------------------------------------------------------------- plain Fast DDS
// Reliable, volatile, keep last 10, preallocated-with-realloc history: ours, set by hand.
template <typename Qos>
Qos plain_qos(Qos q) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 10;
  q.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return q;
}
fdds::DataWriterQos plain_writer_qos(fdds::Publisher* p) {
  return plain_qos(p->get_default_datawriter_qos());
}
fdds::DataReaderQos plain_reader_qos(fdds::Subscriber* s) {
  return plain_qos(s->get_default_datareader_qos());
}

// A hand-written participant with one writer and one reader, as the Fast DDS examples do it.
template <typename Out, typename OutType, typename In, typename InType>
class PlainPeer : public fdds::DataReaderListener {
 public:
  PlainPeer(int domain, const std::string& out_topic, const std::string& in_topic,
            std::function<void(const In&)> on_in)
      : on_in_(std::move(on_in)) {
    auto* f = fdds::DomainParticipantFactory::get_instance();
    participant_ = f->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT);
    fdds::TypeSupport out_type(new OutType());
    fdds::TypeSupport in_type(new InType());
    out_type.register_type(participant_);
    in_type.register_type(participant_);
    auto* out_t =
        participant_->create_topic(out_topic, out_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto* in_t =
        participant_->create_topic(in_topic, in_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    writer_ = publisher_->create_datawriter(out_t, plain_writer_qos(publisher_));
    reader_ = subscriber_->create_datareader(in_t, plain_reader_qos(subscriber_), this);
    if (writer_ == nullptr || reader_ == nullptr)
      throw std::runtime_error("plain DDS setup failed");
  }
  ~PlainPeer() override {
    reader_->set_listener(nullptr);
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_in_(sample_);
    }
  }
  void write(const Out& m) { writer_->write(const_cast<Out*>(&m)); }
  bool matched() {
    fdds::PublicationMatchedStatus ps;
    writer_->get_publication_matched_status(ps);
    fdds::SubscriptionMatchedStatus ss;
    reader_->get_subscription_matched_status(ss);
    return ps.current_count > 0 && ss.current_count > 0;
  }

 private:
  std::function<void(const In&)> on_in_;
  In sample_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

using PlainClient =
    PlainPeer<Observation, qm::msg::ObservationPubSubType, Action, qm::msg::ActionPubSubType>;
using PlainEcho =
    PlainPeer<Action, qm::msg::ActionPubSubType, Observation, qm::msg::ObservationPubSubType>;

// ---------------------------------------------------------------- echo processes
int run_echo(const std::string& impl) {
  qm::ShutdownSignal shutdown;
  if (impl == "runtime") {
    qm::Node node("bench_echo");
    auto pub = node.create_publisher<Action>(kActTopic, qm::Qos::reliable());
    auto sub = node.create_subscription<Observation>(
        kObsTopic, qm::Qos::reliable(), [&](const Observation& o) { pub->publish(answer(o)); });
    shutdown.wait();
  } else {
    PlainEcho* self = nullptr;
    PlainEcho echo(qm::domain_id_from_environment(), qm::dds_topic_name(kActTopic),
                   qm::dds_topic_name(kObsTopic),
                   [&](const Observation& o) { self->write(answer(o)); });
    self = &echo;
    shutdown.wait();
  }
  return 0;
}

pid_t spawn_echo(const char* self, const std::string& impl) {
  std::string a0 = self, a1 = "--echo", a2 = impl;
  char* argv[] = {a0.data(), a1.data(), a2.data(), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv, environ) != 0) {
    throw std::runtime_error("cannot start the echo process");
  }
  return pid;
}

void stop(pid_t pid) {
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
}

struct Stats {
  double p50_us, p99_us, mean_us;
};

Stats stats(std::vector<double> us) {
  std::sort(us.begin(), us.end());
  double sum = 0;
  for (double v : us) sum += v;
  return {us[us.size() / 2], us[static_cast<size_t>(0.99 * (us.size() - 1))], sum / us.size()};
}

// Sends `count` observations one at a time, each after the previous answer arrived.
template <typename Send>
std::vector<double> measure(Mailbox& box, Send send, size_t count) {
  Observation o;
  o.values(std::vector<float>(kObsDim, 0.5f));
  std::vector<double> us;
  us.reserve(count);
  const size_t warmup = 500;
  for (size_t i = 0; i < count + warmup; ++i) {
    o.step(static_cast<uint32_t>(i));
    const auto t0 = std::chrono::steady_clock::now();
    send(o);
    if (!box.wait(static_cast<uint32_t>(i))) throw std::runtime_error("round trip timed out");
    const auto t1 = std::chrono::steady_clock::now();
    if (i >= warmup) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  return us;
}

std::vector<double> run_runtime(const char* self, size_t count) {
  const pid_t echo = spawn_echo(self, "runtime");
  std::vector<double> s;
  {
    qm::Node node("bench_client");
    Mailbox box;
    auto sub = node.create_subscription<Action>(kActTopic, qm::Qos::reliable(),
                                                [&](const Action& a) { box.put(a.step()); });
    auto pub = node.create_publisher<Observation>(kObsTopic, qm::Qos::reliable());
    if (!pub->wait_for_matched(1, 20s) || !sub->wait_for_matched(1, 20s)) {
      stop(echo);
      throw std::runtime_error("echo process did not match");
    }
    std::this_thread::sleep_for(200ms);
    s = measure(
        box, [&](const Observation& o) { pub->publish(o); }, count);
  }
  stop(echo);
  return s;
}

std::vector<double> run_plain(const char* self, size_t count) {
  const pid_t echo = spawn_echo(self, "plain");
  std::vector<double> s;
  {
    Mailbox box;
    PlainClient client(qm::domain_id_from_environment(), qm::dds_topic_name(kObsTopic),
                       qm::dds_topic_name(kActTopic), [&](const Action& a) { box.put(a.step()); });
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (!client.matched()) {
      if (std::chrono::steady_clock::now() > deadline) {
        stop(echo);
        throw std::runtime_error("plain echo process did not match");
      }
      std::this_thread::sleep_for(5ms);
    }
    std::this_thread::sleep_for(200ms);
    s = measure(
        box, [&](const Observation& o) { client.write(o); }, count);
  }
  stop(echo);
  return s;
}

void print(const char* metric, double value, double baseline) {
  // As printf's %.2f and %.3f wrote them.
  auto fixed = [](double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return std::stod(buf);
  };
  const nlohmann::ordered_json line = {{"bench", "dds_roundtrip"},
                                       {"metric", metric},
                                       {"value", fixed(value, 2)},
                                       {"baseline", "plain_fastdds"},
                                       {"baseline_value", fixed(baseline, 2)},
                                       {"ratio", fixed(value / baseline, 3)}};
  std::printf("%s\n", line.dump().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("bench_dds_roundtrip", [&] {
    size_t count = 20000;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--echo" && i + 1 < argc) return run_echo(argv[i + 1]);
      if (a == "--count" && i + 1 < argc) {
        count = std::stoul(argv[++i]);
      } else if (a == "--help") {
        std::cout << "usage: qavatar bench dds_roundtrip [--count N]\n"
                     "Observation->Action round trip between two processes (p50/p99/mean, us),\n"
                     "our runtime vs plain Fast DDS with the same QoS.\n";
        return 0;
      } else {
        throw qm::ConfigError("unknown argument '" + a + "' (usage: dds_roundtrip [--count N])");
      }
    }
    // A private domain, so other processes on the machine do not disturb the figures; with
    // DDS-Security on, the caller's (its keystore's permissions name it; no outsider joins).
    const char* secured = std::getenv("ROS_SECURITY_ENABLE");
    if (secured == nullptr || std::string(secured) != "true") {
      setenv("ROS_DOMAIN_ID", std::to_string(100 + getpid() % 100).c_str(), 1);
    }
    // Interleave the two implementations so drifts in machine load hit both alike.
    std::vector<double> ours_us, plain_us;
    for (int round = 0; round < 2; ++round) {
      const auto p = run_plain(argv[0], count / 2);
      const auto o = run_runtime(argv[0], count / 2);
      plain_us.insert(plain_us.end(), p.begin(), p.end());
      ours_us.insert(ours_us.end(), o.begin(), o.end());
    }
    const Stats ours = stats(ours_us), plain = stats(plain_us);
    const nlohmann::ordered_json trips = {
        {"bench", "dds_roundtrip"}, {"metric", "round_trips"}, {"value", ours_us.size()}};
    std::printf("%s\n", trips.dump().c_str());
    print("p50_us", ours.p50_us, plain.p50_us);
    print("p99_us", ours.p99_us, plain.p99_us);
    print("mean_us", ours.mean_us, plain.mean_us);
    return 0;
  });
}
