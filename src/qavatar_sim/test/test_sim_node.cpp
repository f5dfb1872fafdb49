// sim_node as a separate process over DDS: lockstep with a scripted policy (this test) for two
// episodes, the realtime watchdog and action rejection, signals and bad parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <set>

#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/testing/child_process.hpp"
#include "qavatar_sim/registry.hpp"

namespace qm = qavatar_msgs;
using qavatar_msgs::testing::Child;
using qavatar_msgs::testing::parse_stats;
using namespace std::chrono_literals;

namespace {

// The scripted policy: a deterministic function of (episode, step), including out-of-range
// values that the sim must clip.
std::vector<float> scripted_action(uint32_t episode, uint32_t step, size_t dim) {
  std::vector<float> a(dim);
  for (size_t i = 0; i < dim; ++i)
    a[i] = static_cast<float>(1.3 * std::sin(0.1 * step + 0.7 * i + episode));
  return a;
}

}  // namespace

TEST(SimNode, LockstepTwoEpisodesWithAScriptedPolicy) {
  const int domain = qavatar_msgs::testing::private_domain();
  setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  qm::Node node("scripted_policy");
  const uint32_t kEnv = 3, kHorizon = 50, kSeed = 5;
  const size_t kActDim = 7;

  std::mutex mutex;
  std::condition_variable wake;
  std::deque<qm::msg::Observation> inbox;
  std::vector<qm::msg::Transition> transitions;
  std::vector<qm::msg::EpisodeSummary> episodes;
  auto obs_sub = node.create_subscription<qm::msg::Observation>(
      "/ur5e/observation", qm::Qos::reliable(), [&](const qm::msg::Observation& o) {
        std::lock_guard<std::mutex> lock(mutex);
        inbox.push_back(o);
        wake.notify_all();
      });
  auto tr_sub = node.create_subscription<qm::msg::Transition>(
      "/ur5e/transition", qm::Qos::reliable_keep_all(), [&](const qm::msg::Transition& t) {
        std::lock_guard<std::mutex> lock(mutex);
        transitions.push_back(t);
      });
  auto ep_sub = node.create_subscription<qm::msg::EpisodeSummary>(
      "/ur5e/episode", qm::Qos::reliable(), [&](const qm::msg::EpisodeSummary& e) {
        std::lock_guard<std::mutex> lock(mutex);
        episodes.push_back(e);
      });
  auto act_pub = node.create_publisher<qm::msg::Action>("/ur5e/action", qm::Qos::reliable());

  Child sim(QAVATAR_SIM_NODE,
            {"--params-file",
             QAVATAR_SIM_CONFIG "/sim_node.yaml",
             "-p",
             "env_id:=3",
             "-p",
             "task:=door",
             "-p",
             "robot:=ur5e",
             "-p",
             "mode:=lockstep",
             "-p",
             "episodes:=2",
             "-p",
             "horizon:=50",
             "-p",
             "seed:=5",
             "-p",
             "wait_for_subscribers:=1",
             "-p",
             "models_dir:=" QAVATAR_SIM_SOURCE_MODELS},
            domain);
  ASSERT_EQ(sim.read_line(), "sim_node ready");
  ASSERT_TRUE(act_pub->wait_for_matched(1, 20s));
  ASSERT_TRUE(obs_sub->wait_for_matched(1, 20s));

  // Answer every observation; stop once both episodes were summarised.
  std::set<std::pair<uint32_t, uint32_t>> answered;
  const auto deadline = std::chrono::steady_clock::now() + 90s;
  while (std::chrono::steady_clock::now() < deadline) {
    std::unique_lock<std::mutex> lock(mutex);
    wake.wait_for(lock, 50ms, [&] { return !inbox.empty(); });
    if (episodes.size() >= 2) break;
    if (inbox.empty()) continue;
    const qm::msg::Observation o = inbox.front();
    inbox.pop_front();
    lock.unlock();
    EXPECT_EQ(o.env_id(), kEnv);
    EXPECT_EQ(o.values().size(), 51u);
    answered.insert({o.episode(), o.step()});
    qm::msg::Action a;
    a.env_id(o.env_id());
    a.episode(o.episode());
    a.step(o.step());
    a.values(scripted_action(o.episode(), o.step(), kActDim));
    while (!act_pub->publish(a)) {
    }
  }
  EXPECT_EQ(sim.wait(30s), 0);

  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(transitions.size(), 2u * kHorizon) << "every step's transition, none lost";
  std::map<std::pair<uint32_t, uint32_t>, qm::msg::Transition> by_id;
  for (const auto& t : transitions) {
    EXPECT_EQ(t.env_id(), kEnv);
    EXPECT_TRUE(by_id.emplace(std::make_pair(t.episode(), t.step()), t).second)
        << "duplicate transition";
  }
  ASSERT_EQ(by_id.size(), 2u * kHorizon);
  // The same episodes re-run in-process give the same rewards: the node applied exactly our
  // actions.
  qavatar_sim::TaskConfig config;
  config.horizon = kHorizon;
  auto env = qavatar_sim::make_env("door", "ur5e", config, QAVATAR_SIM_SOURCE_MODELS);
  for (uint32_t ep = 0; ep < 2; ++ep) {
    double sum = 0.0;
    env->reset(kSeed + ep);
    for (uint32_t s = 0; s < kHorizon; ++s) {
      const auto it = by_id.find({ep, s});
      ASSERT_NE(it, by_id.end()) << "episode " << ep << " step " << s;
      const auto& t = it->second;
      const auto a = scripted_action(ep, s, kActDim);
      ASSERT_EQ(t.action().size(), kActDim);
      for (size_t i = 0; i < kActDim; ++i)
        EXPECT_FLOAT_EQ(t.action()[i], std::clamp(a[i], -1.0f, 1.0f));
      EXPECT_EQ(t.truncated(), s == kHorizon - 1);
      EXPECT_EQ(t.terminated(), s == kHorizon - 1);  // horizon_is_terminal: robosuite's default
      if (s + 1 < kHorizon) {
        EXPECT_EQ(t.next_obs(), by_id.at({ep, s + 1}).obs());
      }
      const auto r = env->step(std::vector<double>(a.begin(), a.end()));
      EXPECT_FLOAT_EQ(t.reward(), static_cast<float>(r.reward))
          << "episode " << ep << " step " << s;
      sum += t.reward();
    }
    const auto e = std::find_if(episodes.begin(), episodes.end(),
                                [&](const auto& x) { return x.episode() == ep; });
    ASSERT_NE(e, episodes.end());
    EXPECT_EQ(e->env_id(), kEnv);
    EXPECT_EQ(e->length(), kHorizon);
    EXPECT_NEAR(e->episode_return(), sum, 1e-4 * std::max(1.0, std::abs(sum)));
    EXPECT_EQ(e->success(), false);
  }
  EXPECT_EQ(episodes.size(), 2u);
  EXPECT_GE(answered.size(), 2u * kHorizon);
}

TEST(SimNode, RealtimeHoldsOnSilenceAndRejectsBadActions) {
  const int domain = qavatar_msgs::testing::private_domain(1);
  setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  qm::Node node("bad_policy");
  auto act_pub = node.create_publisher<qm::msg::Action>("/arm0/action", qm::Qos::reliable());
  Child sim(QAVATAR_SIM_NODE,
            {"-p", "task:=wipe", "-p", "robot:=panda", "-p", "mode:=realtime", "-p",
             "namespace:=arm0", "-p", "models_dir:=" QAVATAR_SIM_SOURCE_MODELS},
            domain);
  ASSERT_EQ(sim.read_line(), "sim_node ready");
  ASSERT_TRUE(act_pub->wait_for_matched(1, 20s));
  std::this_thread::sleep_for(300ms);  // silence: the watchdog holds
  qm::msg::Action a;
  a.env_id(0);
  a.episode(0);
  for (int i = 0; i < 10; ++i) {
    a.step(i);
    a.values(i % 2 ? std::vector<float>(3, 0.1f) : std::vector<float>{0, 0, NAN, 0, 0, 0, 0});
    act_pub->publish(a);
    std::this_thread::sleep_for(60ms);
  }
  std::this_thread::sleep_for(100ms);
  sim.signal(SIGTERM);
  const std::string stats = sim.read_until("sim_node stats");
  EXPECT_EQ(sim.wait(20s), 0) << "SIGTERM stops it cleanly";
  const auto s = parse_stats(stats);
  ASSERT_FALSE(s.empty()) << stats;
  EXPECT_GT(s.at("watchdog_holds"), 0u) << stats;
  EXPECT_EQ(s.at("startup_holds"), s.at("watchdog_holds")) << "no valid action ever came";
  EXPECT_GE(s.at("rejected_actions"), 5u) << stats;
  EXPECT_GT(s.at("steps"), 10u) << stats;
}

TEST(SimNode, RealtimeFollowsAStreamOfValidActions) {
  const int domain = qavatar_msgs::testing::private_domain(4);
  setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  qm::Node node("streaming_policy");
  auto act_pub = node.create_publisher<qm::msg::Action>("/ur5e/action", qm::Qos::reliable());
  Child sim(QAVATAR_SIM_NODE,
            {"-p", "task:=door", "-p", "robot:=ur5e", "-p", "mode:=realtime", "-p", "env_id:=1",
             "-p", "models_dir:=" QAVATAR_SIM_SOURCE_MODELS},
            domain);
  ASSERT_EQ(sim.read_line(), "sim_node ready");
  ASSERT_TRUE(act_pub->wait_for_matched(1, 20s));
  qm::msg::Action a;
  a.env_id(1);
  a.episode(0);
  a.values(std::vector<float>(7, 0.05f));
  for (int i = 0; i < 100; ++i) {  // 2.5 s at 40 Hz, faster than the 20 Hz control rate
    a.step(i);
    act_pub->publish(a);
    std::this_thread::sleep_for(25ms);
  }
  sim.signal(SIGINT);
  const auto s = parse_stats(sim.read_until("sim_node stats"));
  EXPECT_EQ(sim.wait(20s), 0);
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.at("rejected_actions"), 0u);
  // Until the first action arrives every step holds (how long that takes is discovery's and the
  // host's load: 57 steps on a loaded CI machine); from then on the stream keeps it in force.
  ASSERT_LE(s.at("startup_holds"), s.at("watchdog_holds"));
  ASSERT_LE(s.at("watchdog_holds"), s.at("steps"));
  const uint64_t followed = s.at("steps") - s.at("startup_holds");
  const uint64_t later_holds = s.at("watchdog_holds") - s.at("startup_holds");
  EXPECT_GE(followed, 20u) << "steps after the first action";
  // A stalled test process (over 100 ms between two sends, on a loaded host) may let a step
  // hold now and then; a node that did not follow the stream would hold nearly every step.
  EXPECT_LE(later_holds, followed / 4)
      << "holds after the first action " << later_holds << " of " << followed;
}

TEST(SimNode, BadParametersExitTwo) {
  const int domain = qavatar_msgs::testing::private_domain(2);
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"-p", "task:=dance"},
                                             {"-p", "mode:=fast"},
                                             {"-p", "horizon:=-3"},
                                             {"-p", "robot:=kuka"},
                                             {"-p", "models_dir:=/nonexistent"},
                                             {"-p", "role:=evaluation", "-p", "mode:=realtime"},
                                             {"--bogus"}}) {
    Child sim(QAVATAR_SIM_NODE, args, domain);
    EXPECT_EQ(sim.wait(20s), 2) << args.back();
  }
}
