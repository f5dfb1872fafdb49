// SAC: configuration, schedule, bad input, hooks, export, and a seeded learning task.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "point_mass_env.hpp"
#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "rl/sac_internals.hpp"
#include "small_sac.hpp"

namespace qc = qavatar_core;

namespace {

qc::SacConfig small_config(uint64_t seed = 0) { return qc::test::small_sac(seed); }

qc::Transition random_transition(std::mt19937_64& rng, int64_t obs_dim, int64_t act_dim) {
  std::normal_distribution<double> n;
  qc::Transition t;
  for (int64_t i = 0; i < obs_dim; ++i) t.observation.push_back(n(rng));
  for (int64_t i = 0; i < act_dim; ++i) t.action.push_back(std::tanh(n(rng)));
  for (int64_t i = 0; i < obs_dim; ++i) t.next_observation.push_back(n(rng));
  t.reward = n(rng);
  t.terminated = n(rng) > 1.5;
  return t;
}

std::string write_file(const std::string& name, const std::string& text) {
  const auto path =
      std::filesystem::temp_directory_path() / (name + "." + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

TEST(SacConfig, ParametersFromYamlWithUnknownKeyAndRangeErrors) {
  auto make = [] {
    qavatar_msgs::Parameters p("qavatar_train");
    qc::declare_sac_parameters(p);
    return p;
  };
  {
    auto p = make();
    p.load_file(write_file("sac_ok",
                           "qavatar_train:\n  ros__parameters:\n    sac:\n      tau: 0.01\n"
                           "      hidden_sizes: [64, 32]\n      batch_size: 128\n"));
    const qc::SacConfig c = qc::sac_config_from_parameters(p);
    EXPECT_DOUBLE_EQ(c.tau, 0.01);
    EXPECT_EQ(c.batch_size, 128);
    EXPECT_EQ(c.hidden_sizes, (std::vector<int64_t>{64, 32}));
    EXPECT_DOUBLE_EQ(c.learning_rate, 3e-4);  // SB3 default kept
    EXPECT_EQ(c.learning_starts, 100);
    EXPECT_EQ(c.buffer_size, 1000000);
  }
  {
    auto p = make();
    try {
      p.load_file(write_file("sac_unknown",
                             "qavatar_train:\n  ros__parameters:\n    sac:\n      taw: 0.01\n"));
      FAIL() << "unknown key accepted";
    } catch (const qavatar_msgs::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("sac.taw"), std::string::npos) << e.what();
    }
  }
  {
    auto p = make();
    try {
      p.load_file(write_file("sac_range",
                             "qavatar_train:\n  ros__parameters:\n    sac:\n      tau: 2.0\n"));
      FAIL() << "tau 2 accepted";
    } catch (const qavatar_msgs::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("sac.tau"), std::string::npos) << e.what();
    }
  }
  {
    auto p = make();
    p.load_file(
        write_file("sac_hidden",
                   "qavatar_train:\n  ros__parameters:\n    sac:\n      hidden_sizes: [64, 0]\n"));
    EXPECT_THROW(qc::sac_config_from_parameters(p), qavatar_msgs::ConfigError);
  }
  qc::SacConfig bad;
  bad.batch_size = 0;
  EXPECT_THROW(qc::Sac(bad, {3, 1, 0.9}), qavatar_msgs::ConfigError);
  EXPECT_THROW(qc::Sac(qc::SacConfig{}, {3, 1, 1.5}), qavatar_msgs::ConfigError);
}

TEST(SacConfig, DimsFromSpecRequireNormalisedActions) {
  qc::test::PointMassEnv env;
  const qc::SacDims d = qc::sac_dims_from_spec(env.spec());
  EXPECT_EQ(d.obs_dim, 1);
  EXPECT_EQ(d.act_dim, 1);
  EXPECT_DOUBLE_EQ(d.gamma, 0.9);
  qc::EnvSpec spec = env.spec();
  spec.action_space.high = {2.0};
  EXPECT_THROW(qc::sac_dims_from_spec(spec), qavatar_msgs::ConfigError);
}

// A model trained on another version of a task is refused, naming both versions; the task
// identity travels in the checkpoint.
TEST(SacCheckpoint, TaskVersionIsRecordedAndAMismatchIsRefused) {
  qc::test::PointMassEnv env;
  qc::EnvSpec spec = env.spec();
  spec.task = "door";
  spec.robot = "panda";
  spec.task_version = 1;
  qc::Sac old_task(small_config(3), qc::sac_dims_from_spec(spec));
  const auto path = std::filesystem::temp_directory_path() /
                    ("task_version." + std::to_string(::getpid()) + ".ckpt");
  old_task.save_checkpoint(path.string(), false);
  const auto loaded = qc::load_sac(path.string());
  EXPECT_EQ(loaded->dims().task, "door");
  EXPECT_EQ(loaded->dims().robot, "panda");
  EXPECT_EQ(loaded->dims().task_version, 1);
  EXPECT_NO_THROW(qc::require_compatible(loaded->dims(), spec, path.string()));
  spec.task_version = 2;
  try {
    qc::require_compatible(loaded->dims(), spec, path.string());
    ADD_FAILURE() << "a version mismatch must be refused";
  } catch (const qavatar_msgs::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("task version 1"), std::string::npos) << what;
    EXPECT_NE(what.find("task version 2"), std::string::npos) << what;
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
  }
  // Unversioned test environments accept any model of the right size.
  spec.task_version = 0;
  EXPECT_NO_THROW(qc::require_compatible(loaded->dims(), spec, path.string()));
  spec.observation_space.names.push_back("extra");
  spec.observation_space.low.push_back(0);
  spec.observation_space.high.push_back(0);
  EXPECT_THROW(qc::require_compatible(loaded->dims(), spec, path.string()),
               qavatar_msgs::ConfigError);
  std::filesystem::remove(path);
}

TEST(Sac, WarmUpThenOneGradientStepPerEnvStep) {
  qc::Sac sac(small_config(), {3, 2, 0.9});
  std::mt19937_64 rng(1);
  for (int i = 0; i < 10; ++i) {
    const auto a = sac.act({0.1, 0.2, 0.3});
    ASSERT_EQ(a.size(), 2u);
    for (double x : a) EXPECT_LE(std::abs(x), 1.0);
    sac.observe(random_transition(rng, 3, 2));
    EXPECT_TRUE(sac.update().empty()) << "updated at env step " << sac.env_steps();
  }
  sac.observe(random_transition(rng, 3, 2));  // env_steps 11 > learning_starts 10
  const qc::Metrics m = sac.update();
  for (const char* key :
       {"critic_loss", "actor_loss", "entropy_coef", "entropy_coef_loss", "entropy", "q_mean",
        "q_pi_mean", "target_q_mean", "n_updates", "n_skipped", "skipped"}) {
    EXPECT_EQ(m.count(key), 1u) << key;
  }
  EXPECT_EQ(m.at("n_updates"), 1.0);
  EXPECT_EQ(m.at("entropy_coef"), 1.0);  // initial coefficient, used before its first step
  EXPECT_LT(sac.entropy_coef(), 1.0);    // first step: log-prob > target entropy -> alpha down
  EXPECT_EQ(sac.n_updates(), 1);
  const auto det1 = sac.act({0.1, 0.2, 0.3}, true), det2 = sac.act({0.1, 0.2, 0.3}, true);
  EXPECT_EQ(det1, det2);
}

TEST(Sac, NonFiniteBatchIsSkippedAndCounted) {
  qc::Sac sac(small_config(), {3, 2, 0.9});
  std::mt19937_64 rng(2);
  qc::Transition t = random_transition(rng, 3, 2);
  t.reward = std::numeric_limits<double>::infinity();
  sac.observe(t);
  const torch::Tensor actor_before = sac.actor().parameters().flat().clone();
  const torch::Tensor critic_before = sac.critic().parameters().flat().clone();
  const qc::Metrics m = sac.train_step();
  EXPECT_EQ(m.at("skipped"), 1.0);
  EXPECT_EQ(m.at("skipped_nonfinite_batch"), 1.0);
  EXPECT_EQ(m.at("n_skipped"), 1.0);
  EXPECT_EQ(sac.n_skipped(), 1);
  EXPECT_EQ(sac.n_updates(), 0);
  EXPECT_TRUE(torch::equal(actor_before, sac.actor().parameters().flat()));
  EXPECT_TRUE(torch::equal(critic_before, sac.critic().parameters().flat()));
  EXPECT_EQ(sac.entropy_coef(), 1.0);
  // Finite data afterwards trains again.
  qc::Sac clean(small_config(), {3, 2, 0.9});
  clean.observe(random_transition(rng, 3, 2));
  EXPECT_EQ(clean.train_step().at("skipped"), 0.0);
}

TEST(Sac, NonFiniteLossIsSkippedAndCounted) {
  qc::Sac sac(small_config(), {3, 2, 0.9});
  std::mt19937_64 rng(3);
  sac.observe(random_transition(rng, 3, 2));
  {  // A critic that outputs NaN: the batch is finite but the loss is not.
    torch::NoGradGuard no_grad;
    torch::Tensor(sac.critic().parameters().flat()).fill_(std::numeric_limits<float>::quiet_NaN());
  }
  const torch::Tensor actor_before = sac.actor().parameters().flat().clone();
  const qc::Metrics m = sac.train_step();
  EXPECT_EQ(m.at("skipped"), 1.0);
  EXPECT_EQ(m.at("skipped_nonfinite_loss"), 1.0);
  EXPECT_EQ(sac.n_skipped(), 1);
  EXPECT_TRUE(torch::equal(actor_before, sac.actor().parameters().flat()));
}

class ShiftingHook : public qc::ActorQHook {
 public:
  explicit ShiftingHook(double shift) : shift_(shift) {}
  void after_critic_step(const qc::SacBatch& batch, qc::Metrics& metrics) override {
    ++calls_;
    EXPECT_EQ(batch.obs.sizes().vec(), (std::vector<int64_t>{32, 3}));
    metrics["hook_calls"] = calls_;
  }
  torch::Tensor actor_q(const qc::SacBatch&, const torch::Tensor& actions,
                        const torch::Tensor& q_min) override {
    EXPECT_EQ(actions.sizes().vec(), (std::vector<int64_t>{32, 2}));
    EXPECT_EQ(q_min.sizes().vec(), (std::vector<int64_t>{32}));
    return q_min + shift_;
  }

 private:
  double shift_;
  int calls_ = 0;
};

TEST(Sac, ActorQHookReplacesTheActorsQTerm) {
  auto run = [](std::shared_ptr<qc::ActorQHook> hook) {
    qc::Sac sac(small_config(5), {3, 2, 0.9});
    sac.set_actor_q_hook(std::move(hook));
    std::mt19937_64 rng(4);
    for (int i = 0; i < 40; ++i) sac.observe(random_transition(rng, 3, 2));
    return sac.train_step();
  };
  const qc::Metrics plain = run(nullptr);
  const qc::Metrics hooked = run(std::make_shared<ShiftingHook>(1000.0));
  EXPECT_EQ(hooked.at("hook_calls"), 1.0);
  EXPECT_NEAR(hooked.at("actor_loss"), plain.at("actor_loss") - 1000.0, 1e-3);
  EXPECT_DOUBLE_EQ(hooked.at("critic_loss"), plain.at("critic_loss"));
}

TEST(Sac, ExportedActorReproducesTheDeterministicAction) {
  qc::Sac sac(small_config(6), {3, 2, 0.9});
  const qc::ActorWeights w = sac.export_actor();
  ASSERT_EQ(w.layers.size(), 3u);
  EXPECT_EQ(w.layers[0].in, 3);
  EXPECT_EQ(w.layers[0].out, 32);
  EXPECT_EQ(w.layers[2].out, 4);  // mean and log-std
  const std::vector<double> obs{0.3, -0.7, 1.1};
  std::vector<double> h(obs);
  for (size_t l = 0; l < w.layers.size(); ++l) {
    const qc::DenseLayer& L = w.layers[l];
    std::vector<double> y(L.out);
    for (int64_t o = 0; o < L.out; ++o) {
      double s = L.bias[o];
      for (int64_t i = 0; i < L.in; ++i) s += L.weight[o * L.in + i] * h[i];
      y[o] = (l + 1 < w.layers.size()) ? std::max(s, 0.0) : s;
    }
    h = y;
  }
  const auto a = sac.act(obs, true);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(a[i], std::tanh(h[i]), 1e-5);
}

double evaluate(qc::Sac& sac, int episodes) {
  qc::test::PointMassEnv env;
  double total = 0.0;
  for (int e = 0; e < episodes; ++e) {
    auto obs = env.reset(100000 + e);
    for (bool done = false; !done;) {
      const qc::StepResult r = env.step(sac.act(obs, true));
      total += r.reward;
      obs = r.observation;
      done = r.terminated || r.truncated;
    }
  }
  return total / episodes;
}

TEST(SacLearning, SolvesPointMassWithin6000Steps) {
  // Stated target: mean deterministic return >= -2.0 over 10 episodes (standing still gives
  // about -10, optimal about -0.5) within 6000 env steps, SB3 defaults but 64-64 networks.
  // Seed 42 gets there at ~2500 steps (-1.98) and keeps improving; the margin absorbs
  // BLAS-kernel-dependent rounding.
  qc::set_compute_threads(1);
  qc::SacConfig config;
  config.hidden_sizes = {64, 64};
  config.seed = 42;
  qc::test::PointMassEnv env;
  qc::Sac sac(config, qc::sac_dims_from_spec(env.spec()));
  const double untrained = evaluate(sac, 10);
  const auto start = std::chrono::steady_clock::now();
  auto obs = env.reset(0);
  uint64_t episode = 0;
  double best = -1e9;
  for (int step = 1; step <= 6000; ++step) {
    const auto action = sac.act(obs);
    const qc::StepResult r = env.step(action);
    sac.observe({obs, action, r.reward, r.observation, r.terminated, r.truncated});
    sac.update();
    obs = r.observation;
    if (r.terminated || r.truncated) obs = env.reset(++episode);
    if (step % 500 == 0) {
      const double ret = evaluate(sac, 10);
      best = std::max(best, ret);
      std::cout << "step " << step << " eval return " << ret << " entropy_coef "
                << sac.entropy_coef() << "\n";
      if (ret >= -1.8) break;  // past the target with a margin: stop early
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "untrained " << untrained << ", best " << best << ", " << seconds << " s\n";
  EXPECT_LT(untrained, -2.0);
  EXPECT_GE(best, -2.0);
  EXPECT_EQ(sac.n_skipped(), 0);
}

}  // namespace
