// Faulty and forging participants against a running training graph (issue: a graph that
// survives foreign and faulty participants). A participant built from our msg/ files, as any
// client on the domain can be: forged LearnerFeedback of every kind, forged EnvSpecs and
// transitions of invented sims. Asserted on the nodes' counters and the learner's run, never
// on timings (generous bounds on how long to wait).
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../graph/graph_harness.hpp"
#include "hostile_client.hpp"

using namespace qavatar_graph_test;

namespace {

constexpr uint64_t kHuge = uint64_t{1} << 62;

// What the forger reads off the domain: the real learner's session, the sim's session.
struct Eavesdropper {
  explicit Eavesdropper(qm::Node& node)
      : feedback(node.create_subscription<qm::msg::LearnerFeedback>(
            "/qavatar/learner_feedback", qm::Qos::latched(),
            [this](const qm::msg::LearnerFeedback& f) { learner_session = f.learner_session(); })),
        spec(node.create_subscription<qm::msg::EnvSpec>(
            "/ur5e/env_spec", qm::Qos::latched(),
            [this](const qm::msg::EnvSpec& s) { sim_session = s.session(); })) {}
  std::atomic<uint64_t> learner_session{0}, sim_session{0};
  std::unique_ptr<qm::Subscription<qm::msg::LearnerFeedback>> feedback;
  std::unique_ptr<qm::Subscription<qm::msg::EnvSpec>> spec;
};

qm::msg::LearnerFeedback feedback(const std::string& run, uint64_t learner_session,
                                  uint64_t sim_session, uint64_t credit, uint64_t held) {
  qm::msg::LearnerFeedback f;
  f.run(run);
  f.learner_session(learner_session);
  f.env_ids({0});
  f.sessions({sim_session});
  f.credit_through({credit});
  f.checkpointed_through({held});
  return f;
}

// The learner of a test that plays it: a node on the graph's domain that reads the sims'
// sessions and publishes feedback.
struct FakeLearner {
  explicit FakeLearner(int domain)
      : node("fake_learner", qm::NodeOptions{domain}),
        ears(node),
        pub(node.create_publisher<qm::msg::LearnerFeedback>("/qavatar/learner_feedback",
                                                            qm::Qos::latched())) {}
  qm::Node node;
  Eavesdropper ears;
  std::unique_ptr<qm::Publisher<qm::msg::LearnerFeedback>> pub;
};

// The nodes `qavatar launch` names in "done; did not end cleanly: a, b" (none when clean).
std::vector<std::string> nodes_not_ended_cleanly(const std::string& launch_log) {
  const std::string marker = "[launch] done; did not end cleanly: ";
  const size_t at = launch_log.find(marker);
  std::vector<std::string> names;
  if (at == std::string::npos) return names;
  std::istringstream list(
      launch_log.substr(at + marker.size(), launch_log.find('\n', at) - at - marker.size()));
  for (std::string name; std::getline(list >> std::ws, name, ',');) names.push_back(name);
  return names;
}

// Whether a line of node `name` in a launch's output contains `text`.
bool logged_by(const std::string& launch_log, const std::string& name, const std::string& text) {
  std::istringstream lines(launch_log);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("[" + name + "] ", 0) == 0 && line.find(text) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

// Every kind of forged feedback the finding listed, sent while the graph trains: another run's,
// twenty of random learner sessions, and the real learner's session with a credit of 2^40, a
// checkpoint acknowledgement of 2^62 (then the learner is killed with SIGKILL) and an evaluation
// request of 2^62 with no seeds. None is obeyed: training goes on, the resumed run has no
// sequence gap, evaluations still run, and each sim counted what it ignored.
TEST(HostileLearner, ForgedFeedbackIsIgnoredTrainingGoesOnAndAKillLosesNothing) {
  const std::string dir = temp_dir("hostile_feedback");
  Graph g;
  g.run = dir + "/run";
  g.add_sim("ur5e", 0);
  g.add_sim("ur5e_eval", 100, "evaluation");
  const std::vector<std::string> base = {"--params-file",
                                         learner_params(dir, 3000, 1000),
                                         "-p",
                                         "out:=" + g.run,
                                         "-p",
                                         "learner.eval_namespace:=ur5e_eval"};
  qm::Node forger("forger", qm::NodeOptions{g.domain});
  StatusWatch status(forger);
  Eavesdropper ears(forger);
  auto forged = forger.create_publisher<qm::msg::LearnerFeedback>("/qavatar/learner_feedback",
                                                                  qm::Qos::latched());
  auto learner = std::make_unique<Child>(QAVATAR_LEARNER_NODE, base, g.domain);
  ASSERT_TRUE(eventually([&] { return status.steps >= 200; }, 120s)) << status.steps;
  ASSERT_NE(ears.learner_session.load(), 0u);
  ASSERT_NE(ears.sim_session.load(), 0u);
  const uint64_t sim = ears.sim_session;
  const uint64_t real_learner = ears.learner_session;  // read before we forge any

  forged->publish(feedback("another_run", 12345, sim, uint64_t{1} << 40, kHuge));
  std::mt19937_64 rng(7);
  for (int i = 0; i < 20; ++i) {
    const uint64_t session = rng() | 1;
    qm::msg::LearnerFeedback f = feedback(g.run, session, sim, uint64_t{1} << 40, kHuge);
    f.eval_request(kHuge);
    forged->publish(f);
    std::this_thread::sleep_for(10ms);
  }
  qm::msg::LearnerFeedback spoof =
      feedback(g.run, real_learner, sim, uint64_t{1} << 40, /*held=*/0);
  spoof.eval_request(kHuge);  // no seeds
  forged->publish(spoof);
  const uint64_t after_forgeries = status.steps;
  EXPECT_TRUE(eventually([&] { return status.steps >= after_forgeries + 300; }, 60s))
      << "training stalled at " << status.steps << " after the forged feedback";

  // A forged acknowledgement of everything, then the learner dies: the sim must still hold
  // what no real checkpoint holds and re-send it to the resumed learner.
  ASSERT_TRUE(eventually([&] { return fs::exists(g.run + "/checkpoints/latest"); }, 120s));
  forged->publish(feedback(g.run, real_learner, sim, 0, kHuge));
  std::this_thread::sleep_for(300ms);
  learner->signal(SIGKILL);
  EXPECT_EQ(learner->wait(10s), 128 + SIGKILL);

  std::vector<std::string> again = base;
  again.insert(again.end(), {"-p", "resume:=true"});
  auto resumed =
      std::make_unique<Child>(QAVATAR_LEARNER_NODE, again, g.domain, /*merge_stderr=*/true);
  std::string log;
  const std::string line = resumed->read_until_containing("learner_node stats", &log);
  ASSERT_EQ(resumed->wait(120s), 0) << log;
  const Stats l = parse_stats(line);
  const std::vector<Stats> s = g.stop_all();
  EXPECT_EQ(l.at("steps"), 3000u);
  EXPECT_EQ(l.at("gaps"), 0u) << "transitions were lost";
  EXPECT_EQ(l.at("inserted"), 3000u);
  EXPECT_GE(l.at("evaluations"), 1u);  // the evaluation sim still serves the real requests
  EXPECT_EQ(l.at("evaluations_abandoned"), 0u);
  const Stats& train_sim = s[0];
  const Stats& eval_sim = s[1];
  EXPECT_GE(train_sim.at("feedback_foreign"), 1u);
  EXPECT_GE(train_sim.at("feedback_other_learner"), 20u);
  EXPECT_GE(train_sim.at("feedback_implausible"), 2u);  // the credit and the acknowledgement
  EXPECT_EQ(train_sim.at("learner_restarts"), 1u);      // the real restart only
  EXPECT_GE(eval_sim.at("feedback_implausible"), 1u);   // the request without seeds
  EXPECT_GE(eval_sim.at("evaluations"), 2u);
}

// Env specs and transitions of sims that are not this run's: a spec of another run, one of this
// run with other sizes than the learner is configured for (both published before the learner
// starts, as the finding had it), and transitions of an invented session. The learner refuses
// the specs, never trains on the invented transitions, and trains on the real sim.
TEST(HostileLearner, ForgedSpecsAndInventedSimsAreRefusedAndTheRealSimIsTrainedOn) {
  const std::string dir = temp_dir("hostile_specs");
  Graph g;
  g.run = dir + "/run";
  qm::Node forger("forger", qm::NodeOptions{g.domain});
  auto spec_a = forger.create_publisher<qm::msg::EnvSpec>("/ur5e/env_spec", qm::Qos::latched());
  qm::Node forger2("forger2", qm::NodeOptions{g.domain});
  auto spec_b = forger2.create_publisher<qm::msg::EnvSpec>("/ur5e/env_spec", qm::Qos::latched());
  auto forged_tr = forger.create_publisher<qm::msg::Transition>("/ur5e/transition",
                                                                qm::Qos::reliable_keep_all());
  qm::msg::EnvSpec e;
  e.env_id(0);
  e.session(4242);
  e.role("train");
  e.task("door");
  e.robot("ur5e");
  e.task_version(3);
  e.obs_dim(5);
  e.act_dim(2);
  e.gamma(0.9);
  e.control_period_s(0.05);
  e.run("another_run");
  spec_a->publish(e);
  e.run(g.run);  // this run, but not the sizes the learner is configured for
  e.session(4343);
  spec_b->publish(e);
  auto learner = std::make_unique<Child>(
      QAVATAR_LEARNER_NODE,
      std::vector<std::string>{"--params-file", learner_params(dir, 600, 0), "-p", "out:=" + g.run,
                               "-p", "learner.obs_dim:=51", "-p", "learner.act_dim:=7"},
      g.domain, /*merge_stderr=*/true);
  // The learner waits for a sim: let it meet the forgeries first, then start the real sim.
  ASSERT_TRUE(spec_a->wait_for_matched(1, 60s));
  ASSERT_TRUE(spec_b->wait_for_matched(1, 60s));
  ASSERT_TRUE(forged_tr->wait_for_matched(1, 60s));
  for (uint32_t i = 1; i <= 50; ++i) {
    qm::msg::Transition t;
    t.env_id(0);
    t.session(4242);
    t.seq(i);
    t.step(i - 1);
    t.obs(std::vector<float>(51, 1.f));
    t.next_obs(std::vector<float>(51, 1.f));
    t.action(std::vector<float>(7, 0.f));
    t.reward(1000.f);
    forged_tr->publish(t);
  }
  ASSERT_TRUE(forged_tr->wait_for_acknowledgments(30s));
  g.add_sim("ur5e", 0);
  std::string log;
  const std::string line = learner->read_until_containing("learner_node stats", &log);
  ASSERT_EQ(learner->wait(120s), 0) << log;
  const Stats l = parse_stats(line);
  g.stop_all();
  EXPECT_GE(l.at("rejected_specs"), 2u) << log;
  // (the second rejection's log line may fall in the first one's throttle window)
  EXPECT_TRUE(log.find("its run is 'another_run'") != std::string::npos ||
              log.find("obs/act 5/2, this learner is configured for 51/7") != std::string::npos)
      << log;
  EXPECT_EQ(l.at("not_admitted"), 50u);
  EXPECT_EQ(l.at("steps"), 600u);
  EXPECT_EQ(l.at("inserted"), 600u);
  EXPECT_EQ(l.at("gaps"), 0u);
}

// A reliable reader that matches and never takes, on every topic the graph publishes (the
// finding: one on /ur5e/transition stalled the keep-all transition writer, and with it the
// learner, after about 5 000 transitions, its history). Training goes past that while they are
// there and to the end after they leave, and the run trained on every transition once. Their
// departure can deadlock a writer inside Fast DDS 2.9 (call_watchdog.hpp; here in 4 of 5 runs,
// always the sim's transition writer): the node's watchdog then exits it with code 3 and the
// launcher respawns it, so the graph runs as the shipped launch files run it, every node with
// respawn. When the deadlocked writer is only deleted at shutdown (seen in CI: the evaluation
// policy's), the watchdog ends that node with code 3 then, and the launch is not clean for it.
TEST(HostileLearner, ReadersThatNeverTakeOnEveryTopicStallNothing) {
  namespace qst = qavatar_system_tests;
  const std::string dir = temp_dir("hostile_stalled");
  const int domain = qm::testing::private_domain();
  auto hostile = std::make_unique<qst::HostileParticipant>(domain);
  std::vector<std::unique_ptr<qst::HostileParticipant::StalledReader>> stalled;
  auto stall = [&](const std::string& topic, const std::string& type, bool reliable = true) {
    qst::EndpointOptions o;
    o.reliable = reliable;
    stalled.push_back(hostile->stalled_reader(topic, type, o));
  };
  for (const std::string ns : {"ur5e", "ur5e_eval"}) {
    stall("rt/" + ns + "/transition", qm::TypeSupportOf<qm::msg::Transition>::kName);
    stall("rt/" + ns + "/observation", qm::TypeSupportOf<qm::msg::Observation>::kName);
    stall("rt/" + ns + "/episode", qm::TypeSupportOf<qm::msg::EpisodeSummary>::kName);
    stall("rt/" + ns + "/env_spec", qm::TypeSupportOf<qm::msg::EnvSpec>::kName);
    stall("rt/" + ns + "/action", qm::TypeSupportOf<qm::msg::Action>::kName);
    stall("rt/" + ns + "/robot_state", qm::TypeSupportOf<qm::msg::RobotState>::kName,
          /*reliable=*/false);  // best effort, as its writer
  }
  stall("rt/qavatar/policy", qm::TypeSupportOf<qm::msg::PolicyWeights>::kName);
  stall("rt/qavatar/learner_feedback", qm::TypeSupportOf<qm::msg::LearnerFeedback>::kName);
  stall("rt/qavatar/status", qm::TypeSupportOf<qm::msg::TrainingStatus>::kName);
  const std::string params = learner_params(dir, 7000, 3000);
  std::ofstream(dir + "/graph.launch.yaml") << R"(launch:
- arg: {name: out}
- node: {pkg: qavatar_sim, exec: sim_node, name: sim, namespace: ur5e, respawn: true,
         param: [{name: horizon, value: 100}, {name: learner_protocol, value: true},
                 {name: run, value: $(var out)}]}
- node: {pkg: qavatar_core, exec: policy_node, name: policy, namespace: ur5e, respawn: true}
- node: {pkg: qavatar_sim, exec: sim_node, name: eval_sim, namespace: ur5e_eval, respawn: true,
         param: [{name: horizon, value: 100}, {name: role, value: evaluation},
                 {name: env_id, value: 100}, {name: run, value: $(var out)}]}
- node: {pkg: qavatar_core, exec: policy_node, name: eval_policy, namespace: ur5e_eval,
         respawn: true, param: [{name: mode, value: deploy}]}
- node: {pkg: qavatar_core, exec: learner_node, name: learner, required: true, respawn: true,
         param: [{from: )" + params +
                                                   R"(}, {name: out, value: $(var out)},
                 {name: resume_if_present, value: true},
                 {name: learner.eval_namespace, value: ur5e_eval}]}
)";
  qm::Node watcher("watcher", qm::NodeOptions{domain});
  StatusWatch status(watcher);
  // The deadlock, when it comes, is waited out for 10 s instead of 30 (every legitimate DDS
  // call of the nodes is bounded by 2 s): the graph's nodes inherit this.
  setenv("QAVATAR_DDS_CALL_TIMEOUT_S", "10", 1);
  // A grace longer than that, so the watchdog, not the launcher's SIGKILL, ends a hung node.
  Child launch(QAVATAR_CLI,
               {"launch", dir + "/graph.launch.yaml", "out:=" + dir + "/run", "--grace", "15"},
               domain, /*merge_stderr=*/true);
  unsetenv("QAVATAR_DDS_CALL_TIMEOUT_S");
  std::mutex m;
  std::string log;
  std::thread reader([&] {
    for (std::string line = launch.read_line(); !line.empty(); line = launch.read_line()) {
      std::lock_guard<std::mutex> lock(m);
      log += line + "\n";
    }
  });
  EXPECT_TRUE(eventually([&] { return status.steps >= 6000; }, 300s))
      << "training stalled at " << status.steps << " with readers that never take";
  for (const auto& r : stalled) EXPECT_GE(r->matched(), 1u) << "a stalled reader never matched";
  stalled.clear();
  hostile.reset();
  const int rc = launch.wait(300s);
  reader.join();
  // Clean, or not clean only for nodes the DDS watchdog ended (and nothing was SIGKILLed).
  const std::vector<std::string> unclean = nodes_not_ended_cleanly(log);
  EXPECT_EQ(rc == 0, unclean.empty()) << log;
  for (const std::string& name : unclean) {
    EXPECT_TRUE(logged_by(log, name, "has not returned for"))
        << name << " did not end cleanly and not by the DDS watchdog:\n"
        << log;
  }
  Stats l;
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("[learner] learner_node stats", 0) == 0) l = parse_stats(line);
  ASSERT_FALSE(l.empty()) << log;
  EXPECT_EQ(l.at("steps"), 7000u);
  EXPECT_EQ(l.at("inserted"), 7000u);
  EXPECT_EQ(l.at("gaps"), 0u) << "transitions were lost";
  EXPECT_TRUE(fs::exists(dir + "/run/best/eval.yaml")) << "no evaluation ran";
  // Not asserted (it happens or not): a node the watchdog ended and the launcher respawned.
  if (log.find("has not returned for") != std::string::npos)
    std::cout << "a Fast DDS deadlock was seen and recovered from:\n" << log << std::endl;
}

// The sim's side of gap repair: feedback of its bound learner asking for a hole (resend_from)
// makes it send again from there, once per request; a hole beyond what it produced is
// ignored. The test is the learner: it admits the sim by listing its session.
TEST(HostileLearner, SimReSendsFromTheHoleItsLearnerReports) {
  Graph g;
  g.run = temp_dir("hostile_resend") + "/run";
  FakeLearner learner(g.domain);
  qm::Node& fake = learner.node;
  std::mutex mutex;
  std::vector<uint64_t> seqs;
  auto transitions = fake.create_subscription<qm::msg::Transition>(
      "/ur5e/transition", qm::Qos::reliable_keep_all(), [&](const qm::msg::Transition& t) {
        std::lock_guard<std::mutex> lock(mutex);
        seqs.push_back(t.seq());
      });
  g.add_sim("ur5e", 0);
  ASSERT_TRUE(eventually([&] { return learner.ears.sim_session.load() != 0; }, 60s));
  const uint64_t sim = learner.ears.sim_session, me = 4242;
  auto received = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return seqs.size();
  };
  for (uint64_t credit = 8; credit <= 40; credit += 8) {  // a window (8) ahead at a time
    learner.pub->publish(feedback(g.run, me, sim, credit, /*held=*/0));
    ASSERT_TRUE(eventually([&] { return received() >= credit; }, 60s)) << received();
  }
  qm::msg::LearnerFeedback hole = feedback(g.run, me, sim, 40, 0);
  hole.resend_from({25});
  learner.pub->publish(hole);
  ASSERT_TRUE(eventually([&] { return received() >= 56; }, 30s)) << received();
  std::this_thread::sleep_for(500ms);  // the same request again soon after: not re-sent twice
  learner.pub->publish(hole);
  qm::msg::LearnerFeedback beyond = feedback(g.run, me, sim, 40, 0);
  beyond.resend_from({100000});
  learner.pub->publish(beyond);
  std::this_thread::sleep_for(500ms);
  const std::vector<Stats> s = g.stop_all();
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(seqs.size(), 56u);  // 1..40, then 25..40 again
  for (size_t i = 0; i < 40; ++i) EXPECT_EQ(seqs[i], i + 1);
  for (size_t i = 40; i < 56; ++i) EXPECT_EQ(seqs[i], i - 15);
  ASSERT_FALSE(s[0].empty());
  EXPECT_EQ(s[0].at("resend_requests"), 1u);
  EXPECT_EQ(s[0].at("steps"), 40u);  // the credit held it there
}

// Once its learner reports published weights (LearnerFeedback.policy_version), a training
// sim's observations ask for weights (min_policy_version 1), so a policy node that has none
// (here: the learner is the test and publishes none) holds the step instead of answering at
// random. Before that, the policy node's uniform warm-up answers.
// The sim takes its 8 steps of initial credit at once, possibly before its observation writer
// has matched this test's reader (wait_for_matched sees the reader's side only); the sim then
// re-sends the pending observation while it waits for credit, so step 8's is seen.
TEST(HostileLearner, OnceTheLearnerHasWeightsTrainingStepsWaitForThem) {
  Graph g;
  g.run = temp_dir("hostile_weights") + "/run";
  FakeLearner learner(g.domain);
  qm::Node& fake = learner.node;
  std::atomic<uint64_t> asking{0}, not_asking{0}, newest_step{0};
  auto obs = fake.create_subscription<qm::msg::Observation>(
      "/ur5e/observation", qm::Qos::reliable(), [&](const qm::msg::Observation& o) {
        ++(o.min_policy_version() > 0 ? asking : not_asking);
        if (o.step() > newest_step) newest_step = o.step();
      });
  g.add_sim("ur5e", 0);
  ASSERT_TRUE(eventually([&] { return learner.ears.sim_session.load() != 0; }, 60s));
  const uint64_t sim = learner.ears.sim_session, me = 4343;
  // Observations are not latched: see the sim's writer before it may step.
  ASSERT_TRUE(obs->wait_for_matched(1, 30s));
  learner.pub->publish(feedback(g.run, me, sim, /*credit=*/8, /*held=*/0));
  // All 8 steps of the credit taken (the observation of step 8 follows the 8th): the next
  // credit is then plausible.
  ASSERT_TRUE(eventually([&] { return newest_step >= 8; }, 60s)) << newest_step;
  EXPECT_EQ(asking.load(), 0u);
  qm::msg::LearnerFeedback with_weights = feedback(g.run, me, sim, 16, 0);
  with_weights.policy_version(7);
  learner.pub->publish(with_weights);
  // The sim re-sends the held observation (observation_resend_s): it keeps asking.
  EXPECT_TRUE(eventually([&] { return asking >= 2; }, 30s)) << asking;
  const std::vector<Stats> s = g.stop_all();  // sim, policy
  ASSERT_EQ(s.size(), 2u);
  EXPECT_LE(s[0].at("steps"), 9u) << "steps were answered without weights";
  EXPECT_GE(s[1].at("held"), 1u);
  EXPECT_EQ(s[1].at("policy_version"), 0u);
}
