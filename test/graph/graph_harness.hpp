#pragma once

// The node graph as separate processes, for the system tests that run it (test_graph, the
// hostile-participant tests): sims, policy nodes and a learner with tiny networks and short
// episodes, on a private domain, each in its own temporary directory.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/testing/child_process.hpp"

namespace qavatar_graph_test {

namespace qm = qavatar_msgs;
namespace fs = std::filesystem;
using qm::testing::Child;
using qm::testing::parse_stats;
using Stats = std::map<std::string, uint64_t>;
using namespace std::chrono_literals;

inline bool eventually(const std::function<bool()>& ok, std::chrono::duration<double> timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (ok()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return ok();
}

// Never a hang: SIGINT to `child` once `timeout` has passed, unless disarmed (or destroyed)
// first; the child's reader then sees the end of its output and the test fails instead.
class Deadline {
 public:
  Deadline(Child& child, std::chrono::seconds timeout)
      : thread_([this, &child, timeout] {
          std::unique_lock<std::mutex> lock(mutex_);
          if (!wake_.wait_for(lock, timeout, [this] { return disarmed_; })) child.signal(SIGINT);
        }) {}
  ~Deadline() { disarm(); }
  void disarm() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      disarmed_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool disarmed_ = false;
  std::thread thread_;
};

inline std::vector<std::string> with_params(const std::vector<std::string>& params) {
  std::vector<std::string> args;
  for (const auto& p : params) {
    args.push_back("-p");
    args.push_back(p);
  }
  return args;
}

// A fresh directory under the system temp dir.
inline std::string temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("qavatar_graph_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

// The learner's parameters: tiny networks, 100-step episodes, evaluation and checkpoints
// every `interval` steps.
inline std::string learner_params(const std::string& dir, int64_t total, int64_t interval) {
  std::ostringstream y;
  y << "learner_node:\n  ros__parameters:\n"
    << "    sac: {hidden_sizes: [32, 32], batch_size: 32, learning_starts: 100,"
       " buffer_size: 20000}\n"
    << "    train: {total_steps: " << total << ", eval_interval: " << interval
    << ", eval_episodes: 2, log_interval: 500, checkpoint_interval: " << interval << "}\n"
    << "    qavatar: {method: sac}\n";
  const std::string path = dir + "/learner.yaml";
  std::ofstream(path) << y.str();
  return path;
}

struct Graph {
  int domain = qm::testing::private_domain();
  std::string run;  // the learner's out: the sims are started for it (admission)
  std::vector<std::unique_ptr<Child>> sims, policies;

  void add_sim(const std::string& ns, int env_id, const std::string& role = "train") {
    sims.push_back(std::make_unique<Child>(
        QAVATAR_SIM_NODE,
        with_params({"task:=door", "robot:=ur5e", "horizon:=100", "namespace:=" + ns,
                     "env_id:=" + std::to_string(env_id), "learner_protocol:=true", "role:=" + role,
                     "run:=" + run, "seed:=" + std::to_string(10 + env_id)}),
        domain));
    policies.push_back(std::make_unique<Child>(
        QAVATAR_POLICY_NODE,
        with_params({"namespace:=" + ns, role == "train" ? "mode:=training" : "mode:=deploy"}),
        domain));
  }
  // SIGINT to every sim and policy node; their stats lines in start order.
  std::vector<Stats> stop_all() {
    std::vector<Stats> out;
    for (auto* group : {&sims, &policies}) {
      for (auto& c : *group) c->signal(SIGINT);
    }
    for (auto* group : {&sims, &policies}) {
      for (auto& c : *group) {
        const std::string line = c->read_until_containing(" stats ");
        EXPECT_EQ(c->wait(30s), 0) << line;
        out.push_back(parse_stats(line));
      }
    }
    return out;
  }
};

// Counts TrainingStatus samples and keeps the newest env_steps.
struct StatusWatch {
  explicit StatusWatch(qm::Node& node)
      : sub(node.create_subscription<qm::msg::TrainingStatus>(
            "/qavatar/status", qm::Qos::reliable(), [this](const qm::msg::TrainingStatus& s) {
              steps = s.env_steps();
              ++samples;
            })) {}
  std::atomic<uint64_t> steps{0};
  std::atomic<uint64_t> samples{0};
  std::unique_ptr<qm::Subscription<qm::msg::TrainingStatus>> sub;
};

}  // namespace qavatar_graph_test
