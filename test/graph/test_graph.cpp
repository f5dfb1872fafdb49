// The node graph as separate processes (docs/node_graph.md): sim_node, policy_node and
// learner_node with tiny networks and short episodes. Each test asserts on the nodes' stats
// lines, the learner's run directory and what the test process sees on the topics.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <thread>

#include "graph_harness.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/testing/child_process.hpp"

using namespace qavatar_graph_test;

namespace {

// A launch file's training sim (Door, 100-step episodes, for the run `out`) and its policy node.
const char* kTrainingSimAndPolicy = R"(- arg: {name: out}
- node: {pkg: qavatar_sim, exec: sim_node, name: sim, namespace: ur5e,
         param: [{name: task, value: door}, {name: horizon, value: 100},
                 {name: learner_protocol, value: true}, {name: run, value: $(var out)}]}
- node: {pkg: qavatar_core, exec: policy_node, name: policy, namespace: ur5e}
)";

size_t count_lines(const std::string& path) {
  std::ifstream in(path);
  size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(Graph, SimPolicyLearnerTrainEvaluateAndWriteTheRunDirectory) {
  const std::string dir = temp_dir("full");
  Graph g;
  g.run = dir + "/run";
  g.add_sim("ur5e", 0);
  g.add_sim("ur5e_eval", 100, "evaluation");
  auto learner = std::make_unique<Child>(
      QAVATAR_LEARNER_NODE,
      std::vector<std::string>{"--params-file", learner_params(dir, 2000, 1000), "-p",
                               "out:=" + dir + "/run", "-p", "learner.eval_namespace:=ur5e_eval"},
      g.domain);
  const std::string line = learner->read_until_containing("learner_node stats");
  ASSERT_EQ(learner->wait(60s), 0) << line;
  const Stats l = parse_stats(line);
  const std::vector<Stats> s = g.stop_all();  // sim, eval sim, policy, eval policy

  EXPECT_EQ(l.at("steps"), 2000u);
  EXPECT_EQ(l.at("inserted"), 2000u);
  EXPECT_EQ(l.at("duplicates"), 0u);
  EXPECT_EQ(l.at("gaps"), 0u);
  EXPECT_EQ(l.at("rejected"), 0u);
  EXPECT_EQ(l.at("update_ratio_ppm"), 1000000u);
  // Every transition the sim produced was received; it ran at most one credit window ahead.
  EXPECT_GE(s[0].at("steps"), 2000u);
  EXPECT_LE(s[0].at("steps"), 2000u + 8u);
  EXPECT_EQ(s[0].at("transitions_resent"), 0u);
  EXPECT_GE(l.at("received"), 2000u);
  EXPECT_LE(l.at("received"), s[0].at("transitions_sent"));
  EXPECT_GT(s[0].at("credit_waits"), 0u);  // the learner throttled the sim
  // Policy versions advanced (first at learning_starts, then after every update, and before
  // each evaluation) and the training policy node used them.
  EXPECT_GE(l.at("policy_version"), 2000u - 100u);
  EXPECT_GT(s[2].at("answered"), 1900u);
  EXPECT_GE(s[2].at("random"), 95u);  // SAC's uniform warm-up before the first weights
  EXPECT_GT(s[2].at("policy_version"), 100u);
  // Two evaluations of two episodes on the evaluation sim, with the deterministic actor.
  EXPECT_EQ(l.at("evaluations"), 2u);
  EXPECT_EQ(s[1].at("evaluations"), 2u);
  EXPECT_EQ(s[1].at("episodes"), 4u);
  EXPECT_EQ(s[1].at("transitions_sent"), 0u);

  const std::string run = dir + "/run";
  for (const char* f : {"config.yaml", "command.txt", "progress.csv", "checkpoints/latest",
                        "best/sac.ckpt", "best/eval.yaml", "final/sac.ckpt"}) {
    EXPECT_TRUE(fs::exists(run + "/" + f)) << f;
  }
  EXPECT_EQ(count_lines(run + "/progress.csv"), 1u + 4u);  // header + a row per 500 steps
  std::ifstream csv(run + "/progress.csv");
  std::string header, row;
  std::getline(csv, header);
  EXPECT_NE(header.find("eval/mean_reward"), std::string::npos);
  std::string last;
  while (std::getline(csv, row)) last = row;
  EXPECT_EQ(last.rfind("2000,", 0), 0u) << last;
}

// The same graph started by `qavatar launch` from a launch file: the launcher ends with the
// required learner and stops the rest; the nodes' stats lines come prefixed with their names.
TEST(Graph, LaunchedGraphRunsToTheEnd) {
  const std::string dir = temp_dir("launched");
  const std::string params = learner_params(dir, 2000, 1000);
  std::ofstream(dir + "/graph.launch.yaml")
      << "launch:\n"
      << kTrainingSimAndPolicy
      << R"(- node: {pkg: qavatar_sim, exec: sim_node, name: eval_sim, namespace: ur5e_eval,
         param: [{name: horizon, value: 100}, {name: role, value: evaluation},
                 {name: env_id, value: 100}, {name: run, value: $(var out)}]}
- node: {pkg: qavatar_core, exec: policy_node, name: eval_policy, namespace: ur5e_eval,
         param: [{name: mode, value: deploy}]}
- node: {pkg: qavatar_core, exec: learner_node, name: learner, required: true,
         param: [{from: )" +
             params + R"(}, {name: out, value: $(var out)},
                 {name: learner.eval_namespace, value: ur5e_eval}]}
)";
  Child launch(QAVATAR_CLI,
               {"launch", dir + "/graph.launch.yaml", "out:=" + dir + "/run", "--grace", "5"},
               qm::testing::private_domain(), /*merge_stderr=*/true);
  std::map<std::string, Stats> stats;  // by node name
  std::string log;
  for (std::string line = launch.read_line(); !line.empty(); line = launch.read_line()) {
    log += line + "\n";
    const size_t close = line.find("] ");
    if (line.rfind("[", 0) == 0 && close != std::string::npos &&
        line.find("_node stats ", close) != std::string::npos) {
      stats[line.substr(1, close - 1)] = parse_stats(line);
    }
  }
  ASSERT_EQ(launch.wait(30s), 0) << log;
  for (const char* name : {"sim", "policy", "eval_sim", "eval_policy", "learner"})
    ASSERT_TRUE(stats.count(name)) << name << "\n" << log;
  const Stats& l = stats["learner"];
  EXPECT_EQ(l.at("steps"), 2000u);
  EXPECT_EQ(l.at("inserted"), 2000u);
  EXPECT_EQ(l.at("gaps"), 0u);
  EXPECT_EQ(l.at("evaluations"), 2u);
  // What the sim sent, the learner received, but for the credit window it may run ahead.
  EXPECT_GE(l.at("received"), 2000u);
  EXPECT_LE(l.at("received"), stats["sim"].at("transitions_sent"));
  EXPECT_LE(stats["sim"].at("transitions_sent"), l.at("received") + 8u);
  EXPECT_GT(stats["policy"].at("policy_version"), 100u);
  EXPECT_EQ(stats["eval_sim"].at("evaluations"), 2u);
  for (const char* f :
       {"config.yaml", "progress.csv", "checkpoints/latest", "best/eval.yaml", "final/sac.ckpt"}) {
    EXPECT_TRUE(fs::exists(dir + "/run/" + f)) << f;
  }
}

// The shipped launch files' learner: respawned when it fails, resuming from its checkpoint
// (resume_if_present), while the sims keep running and re-send what no checkpoint holds.
TEST(Graph, LaunchedLearnerKilledWithSigkillIsRespawnedAndTheRunLosesNothing) {
  const std::string dir = temp_dir("respawn");
  const std::string params = learner_params(dir, 3000, 1000);
  std::ofstream(dir + "/graph.launch.yaml")
      << "launch:\n"
      << kTrainingSimAndPolicy
      << R"(- node: {pkg: qavatar_core, exec: learner_node, name: learner, required: true, respawn: true,
         respawn_delay: 0.5,
         param: [{from: )" +
             params + R"(}, {name: out, value: $(var out)},
                 {name: resume_if_present, value: true}, {name: train.eval_interval, value: 0}]}
)";
  Child launch(QAVATAR_CLI,
               {"launch", dir + "/graph.launch.yaml", "out:=" + dir + "/run", "--grace", "5"},
               qm::testing::private_domain(), /*merge_stderr=*/true);
  std::mutex m;
  std::vector<std::string> lines;
  std::thread reader([&] {
    for (std::string line = launch.read_line(); !line.empty(); line = launch.read_line()) {
      std::lock_guard<std::mutex> lock(m);
      lines.push_back(line);
    }
  });
  auto learner_pid = [&]() -> pid_t {
    std::lock_guard<std::mutex> lock(m);
    for (const auto& l : lines) {
      const size_t at = l.find("[launch] started learner (pid ");
      if (at != std::string::npos) return std::stoi(l.substr(at + 30));
    }
    return 0;
  };
  const bool checkpointed =
      eventually([&] { return fs::exists(dir + "/run/checkpoints/latest"); }, 180s);
  const pid_t pid = learner_pid();
  if (checkpointed && pid > 0) ::kill(pid, SIGKILL);
  const int rc = launch.wait(300s);
  reader.join();
  std::string log;
  Stats l, sim;
  size_t starts = 0;
  for (const auto& line : lines) {
    log += line + "\n";
    if (line.find("[launch] started learner") != std::string::npos) ++starts;
    if (line.rfind("[learner] learner_node stats", 0) == 0) l = parse_stats(line);
    if (line.rfind("[sim] sim_node stats", 0) == 0) sim = parse_stats(line);
  }
  ASSERT_TRUE(checkpointed) << log;
  ASSERT_GT(pid, 0) << log;
  EXPECT_EQ(rc, 0) << log;
  EXPECT_EQ(starts, 2u) << log;
  EXPECT_NE(log.find("learner killed by signal 9 (SIGKILL); respawning"), std::string::npos) << log;
  ASSERT_FALSE(l.empty()) << log;
  EXPECT_EQ(l.at("steps"), 3000u);
  EXPECT_EQ(l.at("inserted"), 3000u);
  EXPECT_EQ(l.at("gaps"), 0u) << "the sims re-sent what no checkpoint held";
  // Every transition the sim produced was trained on, but for the credit window it may run
  // ahead of the learner's end (8): nothing was lost with the killed learner.
  ASSERT_FALSE(sim.empty()) << log;
  EXPECT_GE(sim.at("steps"), 3000u);
  EXPECT_LE(sim.at("steps"), l.at("inserted") + 8u);
}

TEST(Graph, TwoSimsFeedOneLearnerAtTheUpdateToDataRatio) {
  const std::string dir = temp_dir("two");
  Graph g;
  g.run = dir + "/run";
  g.add_sim("ur5e_a", 0);
  g.add_sim("ur5e_b", 1);
  // Both sims and both policy nodes up before the learner: on a loaded machine a policy node
  // that starts late leaves its sim without actions for the whole run. Even so, the first
  // weights can reach one policy node a second after the other under load (seen with ctest
  // -j beside training tests) while its sim waits for them: 6000 steps (three times the old
  // 2000), so that such a start does not decide the shares.
  constexpr uint64_t kRun = 6000;
  for (auto& sim : g.sims)
    ASSERT_EQ(sim->read_until_containing("sim_node ready"), "sim_node ready");
  for (auto& policy : g.policies)
    ASSERT_EQ(policy->read_until_containing("policy_node ready"), "policy_node ready");
  auto learner = std::make_unique<Child>(
      QAVATAR_LEARNER_NODE,
      std::vector<std::string>{"--params-file", learner_params(dir, kRun, 0), "-p",
                               "out:=" + dir + "/run", "-p",
                               "learner.namespaces:=[ur5e_a, ur5e_b]"},
      g.domain, /*merge_stderr=*/true);
  // It waits for a sim on each namespace before its first step (learner.all_sims_wait_s):
  // on a fast machine the first one admitted could otherwise feed the whole run alone.
  std::string log;
  const std::string line = learner->read_until_containing("learner_node stats", &log);
  ASSERT_EQ(learner->wait(60s), 0) << line;
  EXPECT_EQ(log.find("starting without a sim"), std::string::npos) << log;
  const Stats l = parse_stats(line);
  const std::vector<Stats> s = g.stop_all();
  EXPECT_EQ(l.at("inserted"), kRun);
  ASSERT_TRUE(l.count("inserted_env0") && l.count("inserted_env1")) << line;
  EXPECT_EQ(l.at("inserted_env0") + l.at("inserted_env1"), kRun);
  // Both fed the buffer, in about equal shares (each is throttled by its own credit).
  EXPECT_GT(l.at("inserted_env0"), kRun * 3 / 10);
  EXPECT_GT(l.at("inserted_env1"), kRun * 3 / 10);
  EXPECT_EQ(l.at("gaps"), 0u);
  // The ratio: one gradient step per transition after learning_starts, within 5 %.
  EXPECT_NEAR(static_cast<double>(l.at("update_ratio_ppm")) / 1e6, 1.0, 0.05);
  EXPECT_LE(s[0].at("steps"), l.at("inserted_env0") + 8u);
  EXPECT_LE(s[1].at("steps"), l.at("inserted_env1") + 8u);
}

TEST(Graph, LearnerKilledWithSigkillResumesAndNoTransitionIsLost) {
  const std::string dir = temp_dir("kill");
  Graph g;
  g.run = dir + "/run";
  g.add_sim("ur5e", 0);
  const std::string params = learner_params(dir, 3000, 1000);
  const std::vector<std::string> base = {"--params-file",        params, "-p",
                                         "out:=" + dir + "/run", "-p",   "train.eval_interval:=0"};
  qm::Node watcher("graph_test", qm::NodeOptions{g.domain});
  StatusWatch status(watcher);
  auto learner = std::make_unique<Child>(QAVATAR_LEARNER_NODE, base, g.domain);
  // Kill it past the checkpoint at 1000 and before the next one, at any machine speed: once
  // the checkpoint is on disk, freeze the sim (the learner stalls within the credit window, as
  // it has no data) and read where the learner stands from a TrainingStatus sent after the
  // stall. Until that reports a step past 1000, let the sim run in 100 ms bursts (bounded: 120
  // s), never long enough to reach 2000. (A fixed 1.5 s wait here once read env_steps 0 on a
  // loaded machine: no TrainingStatus had arrived yet.)
  const std::string latest = dir + "/run/checkpoints/latest";
  ASSERT_TRUE(eventually([&] { return std::filesystem::exists(latest); }, 120s));
  std::this_thread::sleep_for(100ms);
  g.sims[0]->signal(SIGSTOP);
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  uint64_t killed_at = 0;
  while (true) {
    const uint64_t seen = status.samples;
    // Two new samples: the second was sent a second after the first, after the stall.
    ASSERT_TRUE(eventually([&] { return status.samples >= seen + 2; }, 30s))
        << "no TrainingStatus from the learner for 30 s (newest env_steps " << status.steps << ", "
        << status.samples << " samples)";
    killed_at = status.steps;
    if (killed_at > 1000u || std::chrono::steady_clock::now() > deadline) break;
    g.sims[0]->signal(SIGCONT);
    std::this_thread::sleep_for(100ms);
    g.sims[0]->signal(SIGSTOP);
  }
  learner->signal(SIGKILL);
  EXPECT_EQ(learner->wait(10s), 128 + SIGKILL);
  g.sims[0]->signal(SIGCONT);
  ASSERT_GT(killed_at, 1000u) << "the learner reported no step past 1000 within 120 s";
  ASSERT_LT(killed_at, 2000u);
  std::this_thread::sleep_for(1s);  // the sim waits for credit meanwhile

  std::vector<std::string> again = base;
  again.insert(again.end(), {"-p", "resume:=true"});
  auto resumed = std::make_unique<Child>(QAVATAR_LEARNER_NODE, again, g.domain,
                                         /*merge_stderr=*/true);
  std::string log;
  const std::string line = resumed->read_until_containing("learner_node stats", &log);
  ASSERT_EQ(resumed->wait(60s), 0) << log;
  const Stats l = parse_stats(line);
  const std::vector<Stats> s = g.stop_all();
  // The step counter continued from the checkpoint with its buffer.
  EXPECT_NE(log.find("at step 1000, replay buffer 1000 transitions"), std::string::npos) << log;
  EXPECT_EQ(l.at("steps"), 3000u);
  EXPECT_EQ(l.at("buffer"), 3000u);
  // What the sim produced after the checkpoint was re-sent: nothing is missing.
  EXPECT_EQ(l.at("gaps"), 0u);
  EXPECT_EQ(l.at("inserted"), 3000u);
  EXPECT_EQ(s[0].at("learner_restarts"), 1u);
  EXPECT_GE(s[0].at("transitions_resent"), killed_at - 1000u);
}

// Hand-built weights: obs 3 -> 4 -> 2 * act 2.
qm::msg::PolicyWeights small_weights(uint64_t version) {
  qm::msg::PolicyWeights w;
  w.version(version);
  w.architecture("tanh_gaussian_mlp_relu");
  w.layer_sizes({3, 4, 4});
  std::vector<float> v;
  for (int i = 0; i < 3 * 4 + 4 + 4 * 4 + 4; ++i)
    v.push_back(0.05f * static_cast<float>(i % 7) - 0.1f);
  w.values(v);
  return w;
}

qm::msg::Observation observation(uint32_t episode, uint32_t step, std::vector<float> v) {
  qm::msg::Observation o;
  o.env_id(0);
  o.episode(episode);
  o.step(step);
  o.values(std::move(v));
  return o;
}

TEST(Graph, RestartedPolicyNodeGetsTheLatestWeightsAndBadInputIsCounted) {
  Graph g;
  qm::Node test("graph_test", qm::NodeOptions{g.domain});
  auto weights =
      test.create_publisher<qm::msg::PolicyWeights>("/qavatar/policy", qm::Qos::latched());
  auto obs = test.create_publisher<qm::msg::Observation>("/ns/observation", qm::Qos::reliable());
  std::mutex m;
  std::vector<qm::msg::Action> actions;
  auto sub = test.create_subscription<qm::msg::Action>("/ns/action", qm::Qos::reliable(),
                                                       [&](const qm::msg::Action& a) {
                                                         std::lock_guard<std::mutex> lock(m);
                                                         actions.push_back(a);
                                                       });
  ASSERT_TRUE(weights->publish(small_weights(7)));  // once: never republished below
  auto answered = [&](size_t n, std::chrono::duration<double> timeout = 20s) {
    return eventually(
        [&] {
          std::lock_guard<std::mutex> lock(m);
          return actions.size() >= n;
        },
        timeout);
  };
  for (int round = 0; round < 2; ++round) {  // start, kill -9, start again
    {
      std::lock_guard<std::mutex> lock(m);
      actions.clear();
    }
    // Its log in the second round: the test waits for each rejection of bad weights.
    auto policy =
        std::make_unique<Child>(QAVATAR_POLICY_NODE, with_params({"namespace:=ns", "mode:=deploy"}),
                                g.domain, /*merge_stderr=*/round == 1);
    ASSERT_EQ(policy->read_until_containing("policy_node ready"), "policy_node ready");
    ASSERT_TRUE(obs->wait_for_matched(1, 20s));
    ASSERT_TRUE(sub->wait_for_matched(1, 20s));
    // Deploy mode holds until weights arrive; the latched ones arrive without a republish. An
    // observation taken before them is not answered: sent again every 0.5 s, as a sim does.
    bool got = false;
    for (int i = 0; i < 100 && !got; ++i) {
      obs->publish(observation(0, 0, {0.1f, 0.2f, 0.3f}));
      got = answered(1, 500ms) || got;
    }
    ASSERT_TRUE(got) << "round " << round;
    {
      std::lock_guard<std::mutex> lock(m);
      EXPECT_EQ(actions.front().policy_version(), 7u);
      ASSERT_EQ(actions.front().values().size(), 2u);
      for (float v : actions.front().values()) EXPECT_TRUE(std::isfinite(v) && std::abs(v) <= 1.f);
    }
    if (round == 0) {
      policy->signal(SIGKILL);
      policy->wait(10s);
      continue;
    }
    // Bad input: weights that do not fit, observations of the wrong size and with NaN. The
    // first weights are the sample that once killed every policy node (SIGSEGV): layer sizes
    // whose value count wraps in size_t to the 19 998 values it carries.
    auto wrapping = small_weights(8);
    wrapping.layer_sizes({10000u, 10000u, 4294967296u - 10000u, 4294967294u});
    wrapping.values(std::vector<float>(19998, 0.0f));
    auto not_finite = small_weights(9);
    not_finite.values()[5] = NAN;
    auto bad = small_weights(10);
    bad.layer_sizes({3, 5, 4});
    for (const auto* w : {&wrapping, &not_finite, &bad}) {
      // One at a time (latched, depth 1: a sample not yet taken would be replaced), each
      // after the log throttle's 2 s so that its rejection is logged.
      ASSERT_TRUE(weights->publish(*w));
      const std::string v = std::to_string(w->version());
      ASSERT_NE(policy->read_until_containing("rejected policy weights version " + v), "") << v;
      std::this_thread::sleep_for(2100ms);
    }
    obs->publish(observation(0, 1, {0.1f, 0.2f}));
    obs->publish(observation(0, 1, {0.1f, NAN, 0.3f}));
    size_t before;
    {
      std::lock_guard<std::mutex> lock(m);
      before = actions.size();
    }
    // The valid one is re-sent until answered, as a sim re-sends a pending observation (once,
    // under ASan beside other runs, a single one went unanswered for 20 s).
    bool answered_valid = false;
    for (int i = 0; i < 5 && !answered_valid; ++i) {
      obs->publish(observation(0, 1, {0.1f, 0.2f, 0.3f}));
      answered_valid = answered(before + 1);
    }
    ASSERT_TRUE(answered_valid);
    {
      std::lock_guard<std::mutex> lock(m);
      EXPECT_EQ(actions.back().policy_version(), 7u);  // the bad weights were not taken
    }
    policy->signal(SIGINT);
    const Stats p = parse_stats(policy->read_until_containing("policy_node stats"));
    EXPECT_EQ(policy->wait(20s), 0);
    EXPECT_EQ(p.at("rejected_weights"), 3u);
    EXPECT_EQ(p.at("rejected_observations"), 2u);
    EXPECT_EQ(p.at("policy_version"), 7u);
  }
}

// A train EnvSpec of sizes no actor can have (a broken or hostile peer) is refused, logged and
// not adopted: the learner sizes no networks from it and keeps waiting for a sim.
TEST(Graph, LearnerRefusesAnEnvSpecOfImpossibleSizes) {
  const std::string dir = temp_dir("spec");
  const int domain = qm::testing::private_domain();
  qm::Node test("graph_test", qm::NodeOptions{domain});
  auto specs = test.create_publisher<qm::msg::EnvSpec>("/ur5e/env_spec", qm::Qos::latched());
  qm::msg::EnvSpec spec;
  spec.role("train");
  spec.task("door");
  spec.robot("ur5e");
  spec.task_version(1);
  spec.obs_dim(1u << 20);
  spec.act_dim(7);
  spec.gamma(0.99);
  spec.control_period_s(0.05);
  ASSERT_TRUE(specs->publish(spec));
  Child learner(QAVATAR_LEARNER_NODE,
                {"--params-file", learner_params(dir, 2000, 0), "-p", "out:=" + dir + "/run"},
                domain,
                /*merge_stderr=*/true);
  std::string log;
  const std::string line = learner.read_until_containing("rejected an env spec of env 0", &log);
  ASSERT_NE(line.find("obs_dim 1048576, expected 1..65536"), std::string::npos) << line << log;
  learner.signal(SIGINT);
  EXPECT_EQ(learner.wait(30s), 0);  // stopped while waiting for a sim: nothing was set up
  EXPECT_FALSE(fs::exists(dir + "/run/config.yaml"));
}

qm::msg::Transition transition(uint64_t session, uint64_t seq, uint32_t step,
                               std::vector<float> obs) {
  qm::msg::Transition t;
  t.env_id(0);
  t.session(session);
  t.seq(seq);
  t.episode(0);
  t.step(step);
  t.obs(obs);
  t.next_obs(obs);
  t.action({0.5f, -0.5f});
  t.reward(1.0f);
  return t;
}

// The env spec of a test-made sim of session 9 (obs 3, act 2) for the run `run`.
qm::msg::EnvSpec small_spec(const std::string& run) {
  qm::msg::EnvSpec e;
  e.session(9);
  e.role("train");
  e.task("door");
  e.robot("ur5e");
  e.task_version(2);
  e.obs_dim(3);
  e.act_dim(2);
  e.gamma(0.9);
  e.control_period_s(0.05);
  e.run(run);
  return e;
}

// A test-made sim of session 9: publishes its env spec for `run`, and sees from the learner's
// feedback whether it was admitted and which hole (resend_from) the learner asks for.
struct FakeSim {
  FakeSim(int domain, const std::string& run)
      : node("graph_test", qm::NodeOptions{domain}),
        spec(node.create_publisher<qm::msg::EnvSpec>("/ur5e/env_spec", qm::Qos::latched())),
        tr(node.create_publisher<qm::msg::Transition>("/ur5e/transition",
                                                      qm::Qos::reliable_stream())),
        feedback(node.create_subscription<qm::msg::LearnerFeedback>(
            "/qavatar/learner_feedback", qm::Qos::latched(),
            [this](const qm::msg::LearnerFeedback& f) {
              for (size_t i = 0; i < f.sessions().size(); ++i) {
                if (f.sessions()[i] != 9) continue;
                admitted = true;
                if (i < f.resend_from().size() && f.resend_from()[i] != 0)
                  asked = f.resend_from()[i];
              }
            })) {
    spec->publish(small_spec(run));
  }
  qm::Node node;
  std::unique_ptr<qm::Publisher<qm::msg::EnvSpec>> spec;
  std::unique_ptr<qm::Publisher<qm::msg::Transition>> tr;
  std::atomic<bool> admitted{false};
  std::atomic<uint64_t> asked{0};  // the newest non-zero resend_from for us
  std::unique_ptr<qm::Subscription<qm::msg::LearnerFeedback>> feedback;
};

TEST(Graph, LearnerCountsForeignTransitionsAndKeepsTraining) {
  const std::string dir = temp_dir("foreign");
  Graph g;
  FakeSim sim(g.domain, dir + "/run");
  auto learner =
      std::make_unique<Child>(QAVATAR_LEARNER_NODE,
                              std::vector<std::string>{"--params-file", learner_params(dir, 150, 0),
                                                       "-p", "out:=" + dir + "/run"},
                              g.domain);
  ASSERT_TRUE(sim.tr->wait_for_matched(1, 30s));
  // As a sim does: send once the learner's feedback lists (admitted) this session.
  ASSERT_TRUE(eventually([&] { return sim.admitted.load(); }, 30s));
  sim.tr->publish(transition(9, 1, 0, {1.f, 2.f}));       // wrong observation size
  sim.tr->publish(transition(9, 1, 0, {1.f, NAN, 2.f}));  // non-finite
  sim.tr->publish(transition(0, 1, 0, {1.f, 2.f, 3.f}));  // no session: not admitted
  // An invented sim session (no env spec of this run announced it): never trained on.
  for (uint32_t i = 1; i <= 20; ++i) {
    qm::msg::Transition forged = transition(7777, i, i - 1, {1.f, 2.f, 3.f});
    forged.reward(1000.f);
    sim.tr->publish(forged);
  }
  for (uint32_t i = 1; i <= 100; ++i) sim.tr->publish(transition(9, i, i - 1, {1.f, 2.f, 3.f}));
  sim.tr->publish(transition(9, 50, 49, {1.f, 2.f, 3.f}));  // a duplicate
  for (uint32_t i = 101; i <= 150; ++i) sim.tr->publish(transition(9, i, i - 1, {1.f, 2.f, 3.f}));
  const std::string line = learner->read_until_containing("learner_node stats");
  ASSERT_EQ(learner->wait(60s), 0) << line;
  const Stats l = parse_stats(line);
  EXPECT_EQ(l.at("rejected"), 2u);
  EXPECT_EQ(l.at("not_admitted"), 21u);
  EXPECT_EQ(l.at("steps"), 150u);  // a run's steps are the transitions it trained on
  EXPECT_EQ(l.at("duplicates"), 1u);
  EXPECT_EQ(l.at("inserted"), 150u);
  EXPECT_EQ(l.at("gaps"), 0u);
  EXPECT_EQ(l.at("updates"), 50u);  // trained on after learning_starts (100)
}

// A learner listing a namespace no sim ever comes to waits learner.all_sims_wait_s for it,
// then trains on the sim it has and says which namespace it started without.
TEST(Graph, LearnerStartsWithoutANamespaceThatNoSimComesTo) {
  const std::string dir = temp_dir("absent");
  Graph g;
  FakeSim sim(g.domain, dir + "/run");
  Child learner(QAVATAR_LEARNER_NODE,
                {"--params-file", learner_params(dir, 150, 0), "-p", "out:=" + dir + "/run", "-p",
                 "learner.namespaces:=[ur5e, absent]", "-p", "learner.all_sims_wait_s:=1"},
                g.domain, /*merge_stderr=*/true);
  std::string log;
  const std::string started = learner.read_until_containing("starting without a sim on", &log);
  EXPECT_NE(started.find("starting without a sim on /absent (none admitted after 1 s"),
            std::string::npos)
      << started << log;
  ASSERT_TRUE(eventually([&] { return sim.admitted.load(); }, 30s)) << log;
  for (uint32_t i = 1; i <= 150; ++i) sim.tr->publish(transition(9, i, i - 1, {1.f, 2.f, 3.f}));
  const std::string line = learner.read_until_containing("learner_node stats", &log);
  ASSERT_EQ(learner.wait(60s), 0) << line << log;
  const Stats l = parse_stats(line);
  EXPECT_EQ(l.at("inserted"), 150u) << line;
  EXPECT_EQ(l.at("inserted_env0"), 150u) << line;
}

// Gap repair, the learner's side: a hole in a sim's stream (51 missing) makes the learner
// drop what follows it, ask for the hole in its feedback (resend_from), and train on the
// re-sent transitions: every one once, no gap. The test is the sim.
TEST(Graph, LearnerAsksForAHoleAndTrainsOnEveryTransitionOnce) {
  const std::string dir = temp_dir("hole");
  Graph g;
  FakeSim sim(g.domain, dir + "/run");
  Child learner(QAVATAR_LEARNER_NODE,
                {"--params-file", learner_params(dir, 150, 0), "-p", "out:=" + dir + "/run"},
                g.domain);
  ASSERT_TRUE(eventually([&] { return sim.admitted.load(); }, 30s));
  for (uint32_t i = 1; i <= 60; ++i)
    if (i != 51) sim.tr->publish(transition(9, i, i - 1, {1.f, 2.f, 3.f}));
  ASSERT_TRUE(eventually([&] { return sim.asked.load() != 0; }, 30s));
  EXPECT_EQ(sim.asked.load(), 51u);
  for (uint32_t i = 51; i <= 150; ++i) sim.tr->publish(transition(9, i, i - 1, {1.f, 2.f, 3.f}));
  const std::string line = learner.read_until_containing("learner_node stats");
  ASSERT_EQ(learner.wait(60s), 0) << line;
  const Stats l = parse_stats(line);
  EXPECT_EQ(l.at("inserted"), 150u) << line;
  EXPECT_EQ(l.at("steps"), 150u) << line;
  EXPECT_EQ(l.at("gaps"), 0u) << line;
  EXPECT_EQ(l.at("holes_repaired"), 1u) << line;
  EXPECT_EQ(l.at("out_of_order"), 9u) << line;  // 52..60, dropped while 51 was missing
  EXPECT_EQ(l.at("duplicates"), 0u) << line;
}

}  // namespace
