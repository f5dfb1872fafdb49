// sim_node (a separate process) against the hostile client: malformed samples, other layouts
// under our type names, ids of other envs and episodes, incompatible QoS, a second publisher
// on its namespace, a transition reader that never takes, floods, and kill -9 restarts. Each
// asserts on the node's counters (its "sim_node stats" line) and on robot_state going on.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "hostile_client.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/serialization.hpp"
#include "qavatar_msgs/testing/child_process.hpp"

namespace qm = qavatar_msgs;
namespace qst = qavatar_system_tests;
using qm::testing::Child;
using qm::testing::parse_stats;
using namespace std::chrono_literals;

namespace {

const char* kActionType = qm::TypeSupportOf<qm::msg::Action>::kName;
const char* kActionHash = qm::TypeSupportOf<qm::msg::Action>::kTypeHash;

bool eventually(const std::function<bool()>& ok, std::chrono::duration<double> timeout = 20s) {
  return qst::eventually(ok, timeout);
}

std::unique_ptr<Child> start_sim(int domain, std::vector<std::string> params,
                                 bool merge_stderr = false) {
  std::vector<std::string> args = {"-p", "task:=door", "-p", "robot:=ur5e"};
  for (const auto& p : params) {
    args.push_back("-p");
    args.push_back(p);
  }
  return std::make_unique<Child>(QAVATAR_SIM_NODE, args, domain, merge_stderr);
}

// SIGINT, then the stats line; fails the test when the node does not exit 0.
std::map<std::string, uint64_t> stop(Child& sim, std::string* log = nullptr) {
  sim.signal(SIGINT);
  const std::string line = sim.read_until("sim_node stats", log);
  EXPECT_EQ(sim.wait(30s), 0) << line;
  return parse_stats(line);
}

// Counts robot_state samples: the arm face is alive while this grows.
struct StateWatch {
  explicit StateWatch(qm::Node& node)
      : sub(node.create_subscription<qm::msg::RobotState>(
            "/ur5e/robot_state", qm::Qos::sensor_data(),
            [this](const qm::msg::RobotState&) { ++count; })) {}
  bool grows_by(uint64_t n, std::chrono::duration<double> timeout = 20s) {
    const uint64_t start = count;
    return eventually([&] { return count >= start + n; }, timeout);
  }
  std::atomic<uint64_t> count{0};
  std::unique_ptr<qm::Subscription<qm::msg::RobotState>> sub;
};

qm::msg::Action action(uint32_t env, uint32_t episode, uint32_t step, std::vector<float> v) {
  qm::msg::Action a;
  a.env_id(env);
  a.episode(episode);
  a.step(step);
  a.values(v);
  return a;
}

// Answers every observation with a small action (a scripted policy), from the listener thread.
struct Responder {
  explicit Responder(qm::Node& node)
      : pub(node.create_publisher<qm::msg::Action>("/ur5e/action", qm::Qos::reliable())),
        sub(node.create_subscription<qm::msg::Observation>(
            "/ur5e/observation", qm::Qos::reliable(), [this](const qm::msg::Observation& o) {
              uint64_t s = o.step();
              uint64_t prev = max_step.load();
              while (s > prev && !max_step.compare_exchange_weak(prev, s)) {
              }
              pub->publish(action(o.env_id(), o.episode(), o.step(), std::vector<float>(7, 0.1f)));
            })) {}
  std::atomic<uint64_t> max_step{0};
  std::unique_ptr<qm::Publisher<qm::msg::Action>> pub;
  std::unique_ptr<qm::Subscription<qm::msg::Observation>> sub;
};

}  // namespace

// Most tests: a realtime sim_node on a private domain, a watch on its robot_state and the
// hostile client on the same domain.
class HostileSimNode : public ::testing::Test {
 protected:
  void start_realtime(int domain_offset) {
    domain_ = qm::testing::private_domain(domain_offset);
    observer_ = std::make_unique<qm::Node>("observer", qm::NodeOptions{domain_});
    state_ = std::make_unique<StateWatch>(*observer_);
    sim_ = start_sim(domain_, {"mode:=realtime"});
    ASSERT_EQ(sim_->read_until("sim_node ready"), "sim_node ready");
    hostile_ = std::make_unique<qst::HostileParticipant>(domain_);
  }
  // A raw-bytes writer on the sim's action topic announcing `hash` ("": none), matched.
  std::unique_ptr<qst::HostileParticipant::RawWriter> action_writer(const std::string& hash) {
    qst::EndpointOptions o;
    if (!hash.empty()) o.user_data = qm::type_hash_user_data(hash.c_str());
    auto w = hostile_->raw_writer("rt/ur5e/action", kActionType, o);
    EXPECT_TRUE(w->wait_for_matched(1, 20));
    return w;
  }
  int domain_ = 0;
  std::unique_ptr<qm::Node> observer_;
  std::unique_ptr<StateWatch> state_;
  std::unique_ptr<Child> sim_;
  std::unique_ptr<qst::HostileParticipant> hostile_;
};

TEST_F(HostileSimNode, MalformedActionSamplesAreCountedAndTheNodeKeepsRunning) {
  ASSERT_NO_FATAL_FAILURE(start_realtime(1));
  auto writer = action_writer(kActionHash);
  ASSERT_TRUE(state_->grows_by(3));

  const auto valid = qm::serialize(action(0, 0, 0, std::vector<float>(7, 0.0f)));
  auto trailing = valid;
  trailing.insert(trailing.end(), {9, 9, 9, 9, 9, 9, 9, 9});  // an extra field
  // The first one is the sample that made the old node abort (exit 134).
  for (const auto& bytes :
       std::vector<std::vector<uint8_t>>{{0xde, 0xad, 0xbe, 0xef, 0, 0, 0, 0},
                                         {0x00, 0x01, 0x00},
                                         std::vector<uint8_t>(valid.begin(), valid.begin() + 20),
                                         trailing}) {
    ASSERT_TRUE(writer->send(bytes));
  }
  EXPECT_TRUE(state_->grows_by(20)) << "robot_state stopped after the malformed samples";
  const auto stats = stop(*sim_);
  EXPECT_EQ(stats.at("decode_failures"), 4u);
  EXPECT_EQ(stats.at("rejected_actions"), 0u);
}

TEST_F(HostileSimNode, AnotherLayoutUnderOurTypeNameIsNotDecodedAsAnAction) {
  ASSERT_NO_FATAL_FAILURE(start_realtime(2));
  // Action with `values` as doubles: what drove the joints at full speed before.
  const auto doubles = qst::cdr_payload([](eprosima::fastcdr::Cdr& c) {
    c << int32_t{0} << uint32_t{0} << uint32_t{0} << uint32_t{0} << uint32_t{0};
    c << std::vector<double>(7, 1.0) << uint64_t{0};
  });
  auto plain = action_writer("");  // no hash: plain Fast DDS
  auto other = action_writer("0123456789abcdef0123456789abcdef");
  auto lying = action_writer(kActionHash);
  ASSERT_TRUE(plain->send(doubles));
  ASSERT_TRUE(other->send(doubles));
  ASSERT_TRUE(lying->send(doubles));  // announces our hash: the strict decoder rejects it
  EXPECT_TRUE(state_->grows_by(20));
  const auto stats = stop(*sim_);
  EXPECT_EQ(stats.at("type_mismatches"), 2u);
  EXPECT_EQ(stats.at("decode_failures"), 1u);
  EXPECT_EQ(stats.at("rejected_actions"), 0u);
}

TEST_F(HostileSimNode, ActionsOfOtherEnvsStaleIdsAndNanAreCountedWithTheirReason) {
  const int domain = qm::testing::private_domain(3);
  qm::Node peer("peer", {domain});
  StateWatch state(peer);
  auto pub = peer.create_publisher<qm::msg::Action>("/ur5e/action", qm::Qos::reliable());
  auto sim = start_sim(domain, {"mode:=realtime"}, /*merge_stderr=*/true);
  ASSERT_EQ(sim->read_until("sim_node ready"), "sim_node ready");
  ASSERT_TRUE(pub->wait_for_matched(1, 20s));
  ASSERT_TRUE(state.grows_by(3));
  for (int i = 0; i < 3; ++i) pub->publish(action(99, 0, 0, std::vector<float>(7, 0.0f)));
  for (int i = 0; i < 2; ++i) pub->publish(action(0, 5, 0, std::vector<float>(7, 0.0f)));
  pub->publish(action(0, 0, 0, {0.f, 0.f, NAN, 0.f, 0.f, 0.f, 0.f}));
  ASSERT_TRUE(pub->wait_for_acknowledgments(10s));
  EXPECT_TRUE(state.grows_by(10));
  std::string log;
  const auto stats = stop(*sim, &log);
  EXPECT_EQ(stats.at("wrong_env_actions"), 3u);
  EXPECT_EQ(stats.at("stale_actions"), 2u);
  EXPECT_EQ(stats.at("rejected_actions"), 1u);
  EXPECT_NE(log.find("for env_id 99"), std::string::npos) << log;
  EXPECT_NE(log.find("non-finite value nan at index 2"), std::string::npos) << log;
}

TEST_F(HostileSimNode, IncompatibleQosIsCountedRequestedAndOffered) {
  const int domain = qm::testing::private_domain(4);
  auto sim = start_sim(domain, {"mode:=realtime"});
  ASSERT_EQ(sim->read_until("sim_node ready"), "sim_node ready");
  qst::HostileParticipant hostile(domain);
  qst::EndpointOptions best_effort;
  best_effort.reliable = false;
  best_effort.user_data = qm::type_hash_user_data(kActionHash);
  // A best-effort writer of actions: the sim's reliable reader cannot match it (requested).
  auto writer = hostile.raw_writer("rt/ur5e/action", kActionType, best_effort);
  // A reliable reader of robot_state: the sim's best-effort writer cannot serve it (offered).
  auto reader =
      hostile.stalled_reader("rt/ur5e/robot_state", qm::TypeSupportOf<qm::msg::RobotState>::kName);
  std::this_thread::sleep_for(3s);  // discovery; no match is expected to wait for
  EXPECT_EQ(writer->matched(), 0u);
  EXPECT_EQ(reader->matched(), 0u);
  const auto stats = stop(*sim);
  EXPECT_GE(stats.at("incompatible_qos_requested"), 1u);
  EXPECT_GE(stats.at("incompatible_qos_offered"), 1u);
}

TEST_F(HostileSimNode, SecondPublisherOnTheNamespaceIsCountedAndExclusiveRefusesToStart) {
  const int domain = qm::testing::private_domain(5);
  auto first = start_sim(domain, {"mode:=realtime"});
  ASSERT_EQ(first->read_until("sim_node ready"), "sim_node ready");
  // A second sim on the same namespace: with exclusive:=true it refuses (exit 1). Under ASan
  // beside two niced flow fits and the suite's other tests it once took over 30 s to start and
  // refuse (8 s when the machine was idle): the wait is only a bound.
  auto second = start_sim(domain, {"mode:=realtime", "exclusive:=true"});
  EXPECT_EQ(second->wait(90s), 1);
  // Without it, it runs, and the first one counts it.
  auto third = start_sim(domain, {"mode:=realtime"});
  ASSERT_EQ(third->read_until("sim_node ready"), "sim_node ready");
  // The first node polls once per second; discovery of the third can take seconds on a loaded
  // machine (two full-suite runs beside a training run missed it at 2.5 s).
  std::this_thread::sleep_for(6s);
  const auto stats = stop(*first);
  EXPECT_GE(stats.at("other_publishers"), 1u);
  const auto third_stats = stop(*third);
  EXPECT_GE(third_stats.at("other_publishers"), 1u);
}

// Discovery is not bounded in time on a loaded host (under the suite beside two training runs
// an exclusive node once found nobody within its 2 s start window and ran): an exclusive node
// that finds another publisher once running stops with exit 1 and says why.
TEST_F(HostileSimNode, AnExclusiveNodeStopsWhenAnotherPublisherComesLater) {
  const int domain = qm::testing::private_domain(13);
  auto exclusive = start_sim(domain, {"mode:=realtime", "exclusive:=true"}, /*merge_stderr=*/true);
  std::string log;
  ASSERT_EQ(exclusive->read_until("sim_node ready", &log), "sim_node ready") << log;
  auto later = start_sim(domain, {"mode:=realtime"});
  ASSERT_EQ(later->read_until("sim_node ready"), "sim_node ready");
  const int rc = exclusive->wait(60s);
  if (rc == -1) exclusive->signal(SIGKILL);  // still running a minute after the other came
  EXPECT_EQ(rc, 1);
  log += exclusive->read_all();
  EXPECT_NE(log.find("exclusive: another participant publishes under /ur5e"), std::string::npos)
      << log;
  stop(*later);  // the other one goes on (exit 0 on SIGINT)
}

TEST_F(HostileSimNode, FloodOfGarbageDoesNotStopTheArmFace) {
  ASSERT_NO_FATAL_FAILURE(start_realtime(6));
  auto writer = action_writer(kActionHash);
  const std::vector<uint8_t> garbage(600, 0xab);
  const auto until = std::chrono::steady_clock::now() + 3s;
  uint64_t sent = 0;
  const uint64_t before = state_->count;
  while (std::chrono::steady_clock::now() < until) {
    writer->send(garbage);
    ++sent;
  }
  // 3 s at 20 Hz is 60 robot_state samples; ask for a third of them during the flood.
  EXPECT_GE(state_->count - before, 20u) << "robot_state during a flood of " << sent;
  const auto stats = stop(*sim_);
  EXPECT_GT(stats.at("decode_failures"), 0u);
  EXPECT_LE(stats.at("decode_failures"), sent);
}

// The old node retried a full transition history inside the control loop: with a reader that
// matches and never takes, lockstep froze after about 5 000 steps (the writer's history) and
// robot_state stopped. Now the loop only ever pushes into the queue.
TEST_F(HostileSimNode, ReaderThatNeverTakesDoesNotFreezeTheControlLoop) {
  const int domain = qm::testing::private_domain(9);
  qst::HostileParticipant hostile(domain);
  auto stalled =
      hostile.stalled_reader("rt/ur5e/transition", qm::TypeSupportOf<qm::msg::Transition>::kName);
  qm::Node policy("policy", {domain});
  StateWatch state(policy);
  Responder responder(policy);
  auto sim = start_sim(domain, {"mode:=lockstep", "horizon:=100000", "wait_for_subscribers:=1",
                                "transition_queue_mib:=16"});
  ASSERT_EQ(sim->read_until("sim_node ready"), "sim_node ready");
  const uint64_t kWellPastTheOldFreeze = 7000;
  EXPECT_TRUE(eventually([&] { return responder.max_step >= kWellPastTheOldFreeze; }, 120s))
      << "lockstep stopped at step " << responder.max_step;
  EXPECT_TRUE(state.grows_by(50));
  const auto stats = stop(*sim);
  EXPECT_GE(stats.at("steps"), kWellPastTheOldFreeze);
  EXPECT_EQ(stats.at("queue_full_pauses"), 0u);
}

// At its bound the queue pauses the episode, robot_state goes on; when the stalled reader
// goes away and a real one comes, everything queued arrives: no queued step is missing.
TEST_F(HostileSimNode, FullQueuePausesTheEpisodeAndDrainsToTheNextReaderWithoutLoss) {
  const int domain = qm::testing::private_domain(10);
  auto hostile = std::make_unique<qst::HostileParticipant>(domain);
  auto stalled =
      hostile->stalled_reader("rt/ur5e/transition", qm::TypeSupportOf<qm::msg::Transition>::kName);
  qm::Node policy("policy", {domain});
  StateWatch state(policy);
  Responder responder(policy);
  // 0.25 MiB: a few hundred Door/UR5e transitions.
  auto sim = start_sim(domain, {"mode:=lockstep", "horizon:=100000", "wait_for_subscribers:=1",
                                "transition_queue_mib:=0.25"});
  ASSERT_EQ(sim->read_until("sim_node ready"), "sim_node ready");
  ASSERT_TRUE(eventually([&] { return responder.max_step > 100; }, 60s));
  // Paused: the step count stands still while robot_state goes on.
  uint64_t paused_at = 0;
  ASSERT_TRUE(eventually(
      [&] {
        const uint64_t s = responder.max_step;
        std::this_thread::sleep_for(500ms);
        paused_at = s;
        return responder.max_step == s;
      },
      60s));
  EXPECT_TRUE(state.grows_by(10, 5s)) << "robot_state stopped while the episode was paused";
  EXPECT_EQ(responder.max_step, paused_at);
  EXPECT_LT(paused_at, 2000u);

  // The stalled reader leaves (its participant too); a real reader takes everything.
  std::mutex mutex;
  std::set<uint32_t> steps;
  uint64_t received = 0;
  auto reader = policy.create_subscription<qm::msg::Transition>(
      "/ur5e/transition", qm::Qos::reliable_keep_all(), [&](const qm::msg::Transition& t) {
        std::lock_guard<std::mutex> lock(mutex);
        if (t.episode() == 0) steps.insert(t.step());
        ++received;
      });
  stalled.reset();
  hostile.reset();
  ASSERT_TRUE(eventually([&] { return responder.max_step > paused_at + 200; }, 60s))
      << "the episode did not resume after the queue drained";
  const auto stats = stop(*sim);
  EXPECT_GT(stats.at("queue_full_pauses"), 0u);
  EXPECT_LE(stats.at("queue_peak_bytes"), stats.at("queue_capacity_bytes"));
  // Acknowledged means in our reader's history; its listener may still be handing them over.
  // Steps below the first one received went to the stalled reader (below).
  const size_t delivered = stats.at("steps") - stats.at("transitions_unsent");
  EXPECT_TRUE(eventually(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return !steps.empty() && *steps.begin() + steps.size() >= delivered;
      },
      10s))
      << "received " << received << " of " << delivered;
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_FALSE(steps.empty());
  // The stalled reader stores (and so acknowledges) its first max_samples; a batch it took
  // whole was delivered to it and released. On a loaded host the first batches are small
  // enough for that (step 0 alone, once): only they may be missing, and nothing after them.
  EXPECT_LE(*steps.begin(), static_cast<uint32_t>(qst::EndpointOptions{}.max_samples));
  EXPECT_EQ(steps.size(), *steps.rbegin() - *steps.begin() + 1) << "a transition is missing";
}

// Realtime with no transition reader at all: transitions wait in the queue; at its bound the
// arm holds (the sim stops advancing) and reports, robot_state goes on at the control rate.
TEST_F(HostileSimNode, RealtimeHoldsTheArmAtTheQueueBoundAndRobotStateGoesOn) {
  const int domain = qm::testing::private_domain(12);
  qm::Node observer("observer", {domain});
  StateWatch state(observer);
  // 0.03 MiB: about 50 transitions, 2.5 s at 20 Hz.
  auto sim = start_sim(domain, {"mode:=realtime", "transition_queue_mib:=0.03"});
  ASSERT_EQ(sim->read_until("sim_node ready"), "sim_node ready");
  std::this_thread::sleep_for(4s);
  EXPECT_TRUE(state.grows_by(20, 5s)) << "robot_state stopped at the queue bound";
  const auto stats = stop(*sim);
  EXPECT_GT(stats.at("queue_full_pauses"), 0u);
  EXPECT_LE(stats.at("queue_peak_bytes"), stats.at("queue_capacity_bytes"));
  EXPECT_EQ(stats.at("transitions_unsent"), stats.at("steps")) << "nothing may be dropped";
  EXPECT_LT(stats.at("steps"), 80u);
}

// A node killed with -9 and restarted rejoins, ten times in a row: the new process's
// observations reach the long-lived policy and its actions reach the new process (lockstep
// steps only then), over the default transport.
TEST_F(HostileSimNode, KilledWithSigkillAndRestartedRejoinsTenTimesInARow) {
  const int domain = qm::testing::private_domain(11);
  qm::Node policy("policy", {domain});
  Responder responder(policy);
  for (int round = 0; round < 10; ++round) {
    auto sim = start_sim(domain, {"mode:=lockstep", "horizon:=100000"});
    ASSERT_EQ(sim->read_until("sim_node ready"), "sim_node ready") << "round " << round;
    responder.max_step = 0;
    EXPECT_TRUE(eventually([&] { return responder.max_step >= 20; }, 30s))
        << "round " << round << ": the restarted node did not rejoin";
    sim->signal(SIGKILL);
    EXPECT_EQ(sim->wait(10s), 128 + SIGKILL);
  }
}
