// Deep QAvatar on cheap C++ environments (no MuJoCo): a 2-D point mass as the source domain,
// the same task with permuted and scaled dimensions as the target; a source trained on the
// negated reward as a useless (adversarial) source.
#include <gtest/gtest.h>
#include <unistd.h>
#include "qavatar_core/nn/torch_api.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numeric>
#include <optional>

#include "point_mass_2d_env.hpp"
#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/io/checkpoint.hpp"
#include "qavatar_core/nn/mapping.hpp"
#include "qavatar_core/rl/evaluation.hpp"
#include "qavatar_core/rl/source_flows.hpp"
#include "qavatar_core/rl/trainer.hpp"
#include "qavatar_msgs/errors.hpp"
#include "rl/methods/qavatar/qavatar_internals.hpp"
#include "rl/sac_internals.hpp"
#include "run_files.hpp"
#include "small_sac.hpp"

namespace qc = qavatar_core;
namespace fs = std::filesystem;
using qc::test::lines_of;
using qc::test::PointMass2dEnv;
using qc::test::temp_dir;
using qc::test::TransformedEnv;
using qc::test::without_time_columns;

namespace {

qc::SacConfig small_sac(uint64_t seed) { return qc::test::small_sac(seed, 64, 100, 1000000); }

qc::QAvatarConfig small_qavatar(const std::string& method, uint64_t seed) {
  qc::QAvatarConfig c;
  c.method = method;
  c.alpha_interval = 200;
  c.alpha_samples = 4000;
  c.mapping_batch_size = 64;
  c.flow_profile = "test";
  c.seed = seed;
  return c;
}

// Trains in 20-step episodes; calls `after_update` after each env step.
void train(qc::Sac& sac, qc::Env& env, int64_t steps, uint64_t seed,
           const std::function<void()>& after_update = {}) {
  std::vector<double> obs;
  bool reset = true;
  uint64_t episode = 0;
  for (int64_t t = 0; t < steps; ++t) {
    if (reset) obs = env.reset(qc::episode_seed(seed, 0, episode++));
    const std::vector<double> a = sac.act(obs);
    qc::StepResult r = env.step(a);
    sac.observe({obs, a, r.reward, r.observation, r.terminated, r.truncated});
    sac.update();
    if (after_update) after_update();
    reset = r.terminated || r.truncated;
    obs = r.observation;
  }
}

double eval_return(qc::Sac& sac, qc::Env& env) {
  return qc::evaluate_policy(
             env, [&](const std::vector<double>& o) { return sac.act(o, true); }, 20, 77)
      .mean_return();
}

// A source directory as scripts/ship-source writes one, with flows of profile "test".
std::string make_source(const std::string& name, bool negate) {
  const std::string dir = (fs::temp_directory_path() /
                           ("qavatar_test_source_" + name + "." + std::to_string(::getpid())))
                              .string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  PointMass2dEnv env(negate);
  qc::Sac sac(small_sac(11), qc::sac_dims_from_spec(env.spec()));
  train(sac, env, 3000, 11);
  sac.save_checkpoint(dir + "/sac.ckpt", false);
  std::ofstream(dir + "/manifest.yaml")
      << "# test source\ntask: " << env.spec().task
      << "\nrobot: none\ntask_version: 0\nobs_dim: 2\nact_dim: 2\ncheckpoint: sac.ckpt\n";
  qc::FlowProfile p;
  p.name = "test";
  p.couplings = 4;
  p.hidden = 32;
  p.samples = 4000;
  p.learning_rate = 3e-3;
  p.batch_size = 256;
  p.max_epochs = 40;
  p.patience = 10;
  const qc::SourceFlowReport report = qc::fit_source_flows(dir, env, p);
  for (const auto& f : report.flows) {
    std::printf("[source %s] %s flow: %lld epochs, val NLL %.3f, recall %.3f, accuracy %.3f\n",
                name.c_str(), f.part.c_str(), static_cast<long long>(f.epochs), f.val_nll, f.recall,
                f.accuracy);
  }
  std::printf("[source %s] eval return %.2f\n", name.c_str(), eval_return(sac, env));
  return dir;
}

class QAvatarTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    good_ = new std::string(make_source("good", false));
    negated_ = new std::string(make_source("negated", true));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*good_);
    fs::remove_all(*negated_);
    delete good_;
    delete negated_;
  }
  static std::vector<qc::SourceModel> sources(const std::vector<std::string>& dirs) {
    std::vector<qc::SourceModel> v;
    for (const auto& d : dirs) v.emplace_back(d, "test");
    return v;
  }
  static std::string* good_;
  static std::string* negated_;
};
std::string* QAvatarTest::good_ = nullptr;
std::string* QAvatarTest::negated_ = nullptr;

// The target: the source's task with x and y swapped and scaled by 2 and 0.5, actions swapped.
struct PermutedTarget {
  PointMass2dEnv inner;
  TransformedEnv env{inner, {1, 0}, {2.0, 0.5}, {1, 0}, "point_mass_2d_permuted"};
};

}  // namespace

TEST_F(QAvatarTest, APermutedTargetFindsTheSourceConsistentAndAlphaRises) {
  PermutedTarget target;
  qc::Sac sac(small_sac(1), qc::sac_dims_from_spec(target.env.spec()));
  qc::QAvatar qavatar(small_qavatar("qavatar", 1), sac, sources({*good_}));
  std::vector<double> alpha, eps_td, eps_cd;
  int64_t seen = 0;
  train(sac, target.env, 3000, 1, [&] {
    if (qavatar.alpha_estimates() == seen) return;
    seen = qavatar.alpha_estimates();
    alpha.push_back(qavatar.alphas()[0]);
    eps_td.push_back(qavatar.eps_td());
    eps_cd.push_back(qavatar.eps_cd()[0]);
  });
  ASSERT_GE(alpha.size(), 14u);  // one estimate every 200 updates after the first 100 steps
  bool crossed = false;
  for (size_t i = 0; i < alpha.size(); ++i) {
    std::printf("estimate %zu: eps_td %.4f eps_cd %.4f alpha %.3f\n", i, eps_td[i], eps_cd[i],
                alpha[i]);
    crossed = crossed || (eps_cd[i] < eps_td[i] && alpha[i] > 0.5);
  }
  EXPECT_TRUE(crossed) << "within 3000 steps eps_cd never fell below eps_td with alpha > 0.5";
  EXPECT_EQ(qavatar.mapping_skipped(), 0);
}

// Registered as an expected failure (see CMakeLists.txt): measured max alpha 0.34-0.35 and a
// return 33% below SAC's over 3 seeds at 2000 steps.
TEST_F(QAvatarTest, AnAdversarialSourceKeepsAlphaSmallAndReturnsNearSac) {
  // Tolerance, fixed before running: QAvatar's mean final return over 3 seeds within 25% of
  // |SAC's mean| of SAC's.
  double sac_sum = 0.0, qavatar_sum = 0.0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    {
      PermutedTarget target;
      qc::Sac sac(small_sac(seed), qc::sac_dims_from_spec(target.env.spec()));
      train(sac, target.env, 2000, seed);
      sac_sum += eval_return(sac, target.env);
    }
    PermutedTarget target;
    qc::Sac sac(small_sac(seed), qc::sac_dims_from_spec(target.env.spec()));
    qc::QAvatar qavatar(small_qavatar("qavatar", seed), sac, sources({*negated_}));
    double max_alpha = 0.0;
    train(sac, target.env, 2000, seed,
          [&] { max_alpha = std::max(max_alpha, qavatar.alphas()[0]); });
    const double ret = eval_return(sac, target.env);
    qavatar_sum += ret;
    std::printf("seed %llu: max alpha %.3f, QAvatar return %.2f\n",
                static_cast<unsigned long long>(seed), max_alpha, ret);
    EXPECT_GT(qavatar.alpha_estimates(), 0);
    EXPECT_LT(max_alpha, 0.3) << "seed " << seed;
  }
  const double sac_mean = sac_sum / 3, qavatar_mean = qavatar_sum / 3;
  std::printf("mean return over 3 seeds: SAC %.2f, QAvatar with the negated source %.2f\n",
              sac_mean, qavatar_mean);
  EXPECT_GE(qavatar_mean, sac_mean - 0.25 * std::abs(sac_mean));
}

TEST_F(QAvatarTest, WithAGoodAndAnAdversarialSourceTheGoodAlphaDominates) {
  PermutedTarget target;
  qc::Sac sac(small_sac(2), qc::sac_dims_from_spec(target.env.spec()));
  qc::QAvatar qavatar(small_qavatar("qavatar", 2), sac, sources({*good_, *negated_}));
  train(sac, target.env, 2000, 2);
  const std::vector<double> a = qavatar.alphas();
  std::printf("alpha good %.3f, alpha adversarial %.3f\n", a[0], a[1]);
  EXPECT_GT(a[0], a[1]);
  EXPECT_EQ(qavatar.metric_keys().size(), 4u + 6u);
}

TEST_F(QAvatarTest, EachLossStepsOnlyItsOwnParametersAndTheSourcesNeverChange) {
  PermutedTarget target;
  qc::Sac sac(small_sac(3), qc::sac_dims_from_spec(target.env.spec()));
  qc::QAvatarConfig config = small_qavatar("fixed_alpha", 3);  // α > 0 from the start
  qc::QAvatar qavatar(config, sac, sources({*good_}));
  train(sac, target.env, 300, 3);  // fills the buffer; all parts train
  auto& src = qavatar.hook().sources()[0];
  const torch::Tensor src_critic = src.model.sac().critic().parameters().flat().clone();
  const torch::Tensor src_actor = src.model.sac().actor().parameters().flat().clone();
  const torch::Tensor z = torch::linspace(-0.9, 0.9, 4).repeat({3, 1});
  torch::Tensor decoded_before;
  {
    torch::NoGradGuard no_grad;
    decoded_before = src.model.impl().decoder->decode(z);
  }

  // The mapping loss alone (the hook's work beside and after the critic step).
  const torch::Tensor actor0 = sac.actor().parameters().flat().clone();
  const torch::Tensor critic0 = sac.critic().parameters().flat().clone();
  const torch::Tensor mapping0 = src.mapping->parameters().flat().clone();
  qc::Metrics m;
  qc::SacBatch unused;
  qavatar.hook().beside_critic_step();
  qavatar.hook().after_critic_step(unused, m);
  EXPECT_TRUE(torch::equal(sac.actor().parameters().flat(), actor0));
  EXPECT_TRUE(torch::equal(sac.critic().parameters().flat(), critic0));
  EXPECT_FALSE(torch::equal(src.mapping->parameters().flat(), mapping0)) << "mapping not stepped";

  // The hybrid actor term: gradients reach the actions only, not the mapping or the critics.
  torch::Tensor obs = torch::rand({8, 2}) * 2 - 1;
  torch::Tensor act = (torch::rand({8, 2}) * 2 - 1).requires_grad_(true);
  src.mapping->parameters().zero_grad();
  src.model.sac().critic().parameters().zero_grad();
  qc::SacBatch batch;
  batch.obs = obs;
  const torch::Tensor q_min = torch::zeros({8});
  qavatar.hook().actor_q(batch, act, q_min).sum().backward();
  EXPECT_GT(act.grad().abs().sum().item<double>(), 0.0);
  EXPECT_EQ(src.mapping->parameters().flat_grad().abs().sum().item<double>(), 0.0);
  EXPECT_EQ(src.model.sac().critic().parameters().flat_grad().abs().sum().item<double>(), 0.0);

  // A whole gradient step: the actor changes; the source critic, actor and flows never do.
  const torch::Tensor actor1 = sac.actor().parameters().flat().clone();
  sac.train_step();
  EXPECT_FALSE(torch::equal(sac.actor().parameters().flat(), actor1));
  EXPECT_TRUE(torch::equal(src.model.sac().critic().parameters().flat(), src_critic));
  EXPECT_TRUE(torch::equal(src.model.sac().actor().parameters().flat(), src_actor));
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(torch::equal(src.model.impl().decoder->decode(z), decoded_before));
}

// A seeded QAvatar transfer to the permuted target with both test sources.
struct SeededTransfer {
  SeededTransfer(uint64_t seed, const qc::QAvatarConfig& config,
                 std::vector<qc::SourceModel> sources)
      : sac(small_sac(seed), qc::sac_dims_from_spec(target.env.spec())),
        qavatar(config, sac, std::move(sources)) {}
  PermutedTarget target;
  qc::Sac sac;
  qc::QAvatar qavatar;
};

// The α pass shared among two threads (chunks of 64 rows, their sums added in chunk order)
// gives the same ε_td and ε_cd, to the last bit, as on one thread.
TEST_F(QAvatarTest, TheAlphaEstimateIsTheSameOnOneThreadAndOnTwo) {
  auto estimate = [&](int threads) {
    qc::QAvatarConfig config = small_qavatar("qavatar", 8);
    config.alpha_chunk = 64;
    config.alpha_samples = 250;  // a subsample: the rows are drawn too
    SeededTransfer t(8, config, sources({*good_, *negated_}));
    qc::set_compute_threads(1);
    train(t.sac, t.target.env, 400, 8);
    qc::set_compute_threads(threads);
    t.qavatar.hook().estimate_alpha_now();
    qc::set_compute_threads(1);
    std::vector<double> out = {t.qavatar.eps_td()};
    for (double e : t.qavatar.eps_cd()) out.push_back(e);
    out.push_back(static_cast<double>(t.qavatar.alpha_estimates()));
    // What comes after draws from the same generator state.
    out.push_back(t.sac.actor().noise(1, t.qavatar.hook().generator()).sum().item<double>());
    return out;
  };
  const std::vector<double> one = estimate(1), two = estimate(2);
  ASSERT_EQ(one.size(), 5u);
  EXPECT_EQ(one[3], 2.0);  // estimated at the 200th update (of 300) and now
  for (size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i], two[i]) << "value " << i;
}

// Two compute threads train as one does: after 100 seeded updates every parameter of the
// actor, the critics and the mappings agrees to 1e-4 relative. With the test's narrow flows
// the mapping updates run beside the critic step and the α pass is shared; plain SAC (no
// source) runs its matmuls on two BLAS threads.
TEST_F(QAvatarTest, TwoComputeThreadsTrainAsOneDoes) {
  auto trained = [&](int threads, bool with_sources) {
    qc::QAvatarConfig config = small_qavatar("qavatar", 12);
    config.alpha_interval = 25;
    SeededTransfer t(12, config, sources({*good_, *negated_}));
    std::optional<qc::Sac> plain;
    if (!with_sources) plain.emplace(small_sac(12), qc::sac_dims_from_spec(t.target.env.spec()));
    qc::Sac& sac = with_sources ? t.sac : *plain;
    EXPECT_EQ(t.qavatar.hook().runs_beside_critic_step(), true);
    qc::set_compute_threads(threads);
    train(sac, t.target.env, 200, 12);  // updates from step 101
    qc::set_compute_threads(1);
    EXPECT_EQ(sac.n_updates(), 100);
    std::vector<torch::Tensor> p = {sac.actor().parameters().flat().clone(),
                                    sac.critic().parameters().flat().clone()};
    if (with_sources) {
      for (auto& s : t.qavatar.hook().sources())
        p.push_back(s.mapping->parameters().flat().clone());
    }
    return p;
  };
  for (bool with_sources : {true, false}) {
    const auto one = trained(1, with_sources), two = trained(2, with_sources);
    ASSERT_EQ(one.size(), with_sources ? 4u : 2u);
    for (size_t i = 0; i < one.size(); ++i) {
      const double scale = one[i].abs().max().item<double>();
      const double diff = (one[i] - two[i]).abs().max().item<double>();
      EXPECT_LE(diff, 1e-4 * scale) << "parameter set " << i << (with_sources ? "" : " (SAC)");
    }
  }
}

TEST_F(QAvatarTest, ANonFiniteMappingSkipsTheStepAndIsCounted) {
  PermutedTarget target;
  qc::Sac sac(small_sac(4), qc::sac_dims_from_spec(target.env.spec()));
  qc::QAvatar qavatar(small_qavatar("fixed_alpha", 4), sac, sources({*good_}));
  train(sac, target.env, 150, 4);
  auto& src = qavatar.hook().sources()[0];
  {
    torch::NoGradGuard no_grad;
    torch::Tensor p = src.mapping->parameters().flat();
    p.fill_(std::numeric_limits<float>::quiet_NaN());
  }
  const torch::Tensor actor0 = sac.actor().parameters().flat().clone();
  const int64_t skipped0 = sac.n_skipped(), mapping_skipped0 = qavatar.mapping_skipped();
  const qc::Metrics m = sac.train_step();
  EXPECT_EQ(qavatar.mapping_skipped(), mapping_skipped0 + 1);
  EXPECT_EQ(sac.n_skipped(), skipped0 + 1);
  EXPECT_EQ(m.at("skipped_actor_nonfinite"), 1.0);
  EXPECT_TRUE(torch::equal(sac.actor().parameters().flat(), actor0)) << "trained on NaN";
}

namespace {

qc::TrainerConfig small_trainer(int64_t steps, std::vector<std::string> metric_keys) {
  qc::TrainerConfig t = qc::test::small_trainer(steps, 200, 300);
  t.extra_metrics = std::move(metric_keys);
  return t;
}

}  // namespace

TEST_F(QAvatarTest, AnInterruptedAndResumedRunEqualsAnUninterruptedOne) {
  const std::string a = temp_dir("qavatar_straight"), b = temp_dir("qavatar_resumed");
  auto run = [&](const std::string& dir, bool resume, int64_t stop_at) {
    PermutedTarget train_env, eval_env;
    qc::Sac sac(small_sac(resume ? 99 : 6), qc::sac_dims_from_spec(train_env.env.spec()));
    qc::QAvatar qavatar(small_qavatar("qavatar", resume ? 99 : 6), sac, sources({*good_}));
    qc::TrainerConfig config = small_trainer(600, qavatar.metric_keys());
    config.event_log = qavatar.event_log();
    qc::Trainer trainer(config, sac, train_env.env, eval_env.env, dir);
    if (resume) {
      EXPECT_TRUE(trainer.resume());
    }
    trainer.run([&] { return sac.env_steps() >= stop_at; }, nullptr);
    return std::make_tuple(sac.actor().parameters().flat().clone(), qavatar.alphas()[0],
                           qavatar.alpha_estimates());
  };
  const auto straight = run(a, false, 600);
  run(b, false, 300);
  const auto resumed = run(b, true, 600);
  EXPECT_TRUE(torch::equal(std::get<0>(straight), std::get<0>(resumed)))
      << "actor differs after resume";
  EXPECT_EQ(std::get<1>(straight), std::get<1>(resumed));
  EXPECT_GT(std::get<1>(straight), 0.0) << "alpha was never estimated";
  for (const char* file : {"/progress.csv", "/alpha.csv"}) {
    const auto la = lines_of(a + file), lb = lines_of(b + file);
    ASSERT_EQ(la.size(), lb.size()) << file;
    for (size_t i = 0; i < la.size(); ++i) {
      EXPECT_EQ(without_time_columns(la[i]), without_time_columns(lb[i])) << file << " row " << i;
    }
  }
  EXPECT_NE(lines_of(a + "/progress.csv")[0].find("train/alpha"), std::string::npos);
  // alpha.csv: a row per estimate, numbered from 1 in step order, the last one the α in force.
  const auto alpha = lines_of(a + "/alpha.csv");
  EXPECT_EQ(alpha[0], "time/total_timesteps,alpha_estimates,alpha,eps_td,eps_cd");
  ASSERT_EQ(static_cast<int64_t>(alpha.size()) - 1, std::get<2>(straight));
  ASSERT_GE(alpha.size(), 3u) << "fewer than two estimates in 600 steps";
  double previous_step = 0;
  for (size_t i = 1; i < alpha.size(); ++i) {
    std::istringstream row(alpha[i]);
    std::string step, number, value;
    std::getline(row, step, ',');
    std::getline(row, number, ',');
    std::getline(row, value, ',');
    EXPECT_GT(std::stod(step), previous_step) << alpha[i];
    previous_step = std::stod(step);
    EXPECT_EQ(std::stod(number), static_cast<double>(i)) << alpha[i];
    if (i + 1 == alpha.size()) {
      EXPECT_NEAR(std::stod(value), std::get<1>(straight), 1e-6);
    }
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_F(QAvatarTest, BadSourceDirectoriesAreRefusedNamingTheFileAndBothSides) {
  const std::string dir =
      (fs::temp_directory_path() / ("qavatar_test_bad_source." + std::to_string(::getpid())))
          .string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(*good_ + "/sac.ckpt", dir + "/sac.ckpt");
  auto expect_error = [&](const std::string& manifest, const std::string& profile,
                          const std::vector<std::string>& words) {
    std::ofstream(dir + "/manifest.yaml") << manifest;
    try {
      qc::SourceModel m(dir, profile);
      ADD_FAILURE() << "accepted: " << manifest;
    } catch (const qavatar_msgs::ConfigError& e) {
      for (const auto& w : words)
        EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
    }
  };
  const std::string base = "task: point_mass_2d\nrobot: none\ncheckpoint: sac.ckpt\n";
  expect_error(base + "task_version: 0\nobs_dim: 5\nact_dim: 2\n", "",
               {"manifest.yaml", "5/2", "2/2"});
  expect_error(base + "task_version: 3\nobs_dim: 2\nact_dim: 2\n", "",
               {"task version 3", "says 0"});
  expect_error(base + "task_version: 0\nobs_dim: 2\nact_dim: 2\n", "paper",
               {"manifest.yaml", "'paper'", "fit-flow"});
  expect_error("robot: none\n", "", {"manifest.yaml", "'task'"});
  expect_error(base +
                   "task_version: 0\nobs_dim: 2\nact_dim: 2\nflows:\n  test:\n    kind: separate\n"
                   "    state: {file: gone.ckpt}\n    action: {file: gone.ckpt}\n",
               "test", {"gone.ckpt", "not found", "fit-flow"});
  fs::remove_all(dir);
  EXPECT_THROW(qc::SourceModel("/nonexistent/source", ""), qavatar_msgs::ConfigError);
}
