// qavatar bench policy_roundtrip [N]: observation -> action round trip through a policy_node
// process (deploy mode, the Door/UR5e actor shape 46 -> 256 -> 256 -> 2 * 7 with random
// weights), N sequential requests (default 5000) after 200 warm-up ones: p50, p99 and max in
// microseconds, with the load average (the aim, p99 <= 0.5 ms, is for an idle machine); then
// the median cost of publishing those weights (the learner's side of learner.publish_every).
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>

#include "policy_weights.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/testing/child_process.hpp"
#include "qavatar_msgs/topics.hpp"

namespace qm = qavatar_msgs;
namespace qc = qavatar_core;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

// The Door/UR5e actor's shape (46 -> 256 -> 256 -> 2 * 7), small random weights.
qc::ActorWeights random_door_actor(std::mt19937_64& rng) {
  std::normal_distribution<float> g(0.0f, 0.05f);
  qc::ActorWeights w;
  w.obs_dim = 46;
  w.act_dim = 7;
  int64_t in = 46;
  for (int64_t out : {256, 256, 14}) {
    qc::DenseLayer l;
    l.in = in;
    l.out = out;
    for (int64_t i = 0; i < in * out; ++i) l.weight.push_back(g(rng));
    l.bias.assign(static_cast<size_t>(out), 0.0f);
    w.layers.push_back(l);
    in = out;
  }
  return w;
}

// What the policy node answers: the newest step + 1.
struct Answers {
  std::mutex m;
  std::condition_variable cv;
  uint32_t answered = 0;
};

// N sequential observation -> action round trips after 200 warm-up ones, microseconds each;
// empty when one goes unanswered for 5 s.
std::vector<double> round_trips(qm::Publisher<qm::msg::Observation>& obs_pub, Answers& answers,
                                int n, std::mt19937_64& rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  qm::msg::Observation o;
  o.env_id(0);
  o.episode(0);
  std::vector<float> values(46);
  std::vector<double> us;
  for (int i = 0; i < n + 200; ++i) {
    for (float& v : values) v = g(rng);
    o.step(static_cast<uint32_t>(i));
    o.values(values);
    const auto start = Clock::now();
    obs_pub.publish(o);
    std::unique_lock<std::mutex> lock(answers.m);
    if (!answers.cv.wait_for(lock, 5s,
                             [&] { return answers.answered > static_cast<uint32_t>(i); })) {
      std::fprintf(stderr, "policy_roundtrip: no answer to request %d\n", i);
      return {};
    }
    if (i >= 200)
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  }
  std::sort(us.begin(), us.end());
  return us;
}

// What one weights publication costs the learner (the message built from the actor and
// written: the learner's share of learner.publish_every), with the policy node receiving:
// the median of 200, microseconds.
double publish_cost_us(qm::Publisher<qm::msg::PolicyWeights>& weights, const qc::ActorWeights& w) {
  std::vector<double> publish_us;
  for (int i = 0; i < 200; ++i) {
    const auto start = Clock::now();
    weights.publish(qc::to_message(w, static_cast<uint64_t>(2 + i)));
    publish_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
    std::this_thread::sleep_for(20ms);  // about the learner's update time at publish_every 1
  }
  std::sort(publish_us.begin(), publish_us.end());
  return publish_us[publish_us.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 5000;
  if (n <= 0) {
    std::fprintf(stderr, "usage: qavatar bench policy_roundtrip [N]\n");
    return 2;
  }
  // <prefix>/lib/qavatar/bench/this -> <prefix>/lib/qavatar_core/policy_node
  const auto self = std::filesystem::read_symlink("/proc/self/exe");
  const std::string policy_node = (self.parent_path() / "../../qavatar_core/policy_node").string();
  // A private domain; with DDS-Security on, the caller's (its keystore's permissions name it).
  const char* secured = std::getenv("ROS_SECURITY_ENABLE");
  const int domain = secured != nullptr && std::string(secured) == "true"
                         ? qm::domain_id_from_environment()
                         : qm::testing::private_domain(7);
  qm::Node node("bench_policy_roundtrip", qm::NodeOptions{domain});
  auto weights = node.create_publisher<qm::msg::PolicyWeights>(
      qm::topics::name(qm::topics::Topic::kPolicyWeights),
      qm::topics::qos(qm::topics::Topic::kPolicyWeights));
  auto obs_pub =
      node.create_publisher<qm::msg::Observation>("/bench/observation", qm::Qos::reliable());
  Answers answers;
  auto sub = node.create_subscription<qm::msg::Action>(
      "/bench/action", qm::Qos::reliable(), [&](const qm::msg::Action& a) {
        std::lock_guard<std::mutex> lock(answers.m);
        answers.answered = a.step() + 1;
        answers.cv.notify_all();
      });
  std::mt19937_64 rng(1);
  const qc::ActorWeights w = random_door_actor(rng);
  weights->publish(qc::to_message(w, 1));
  qm::testing::Child policy(policy_node, {"-p", "namespace:=bench", "-p", "mode:=deploy"}, domain);
  if (policy.read_line() != "policy_node ready" || !obs_pub->wait_for_matched(1, 20s) ||
      !sub->wait_for_matched(1, 20s)) {
    std::fprintf(stderr, "policy_roundtrip: the policy node did not come up\n");
    return 1;
  }
  const std::vector<double> us = round_trips(*obs_pub, answers, n, rng);
  if (us.empty()) return 1;
  const double publish_us = publish_cost_us(*weights, w);
  policy.signal(SIGINT);
  policy.wait(10s);
  double load = 0;
  std::ifstream("/proc/loadavg") >> load;
  const auto at = [&](double q) { return us[static_cast<size_t>(q * (us.size() - 1))]; };
  auto g4 = [](double v) {  // four significant digits, as the other figures
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return std::stod(buf);
  };
  const nlohmann::ordered_json line = {{"bench", "policy_roundtrip"},
                                       {"metric", "p50_us"},
                                       {"value", g4(at(0.5))},
                                       {"p99_us", g4(at(0.99))},
                                       {"max_us", g4(us.back())},
                                       {"requests", n},
                                       {"weights_publish_p50_us", g4(publish_us)},
                                       {"loadavg_1min", std::round(load * 100) / 100}};
  std::printf("%s\n", line.dump().c_str());
  return 0;
}
