// The policy node's Eigen actor against the LibTorch actor it replaces, and the PolicyWeights
// message both nodes exchange.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../nodes/policy_weights.hpp"
#include "qavatar_core/inference/eigen_actor.hpp"
#include "qavatar_core/rl/sac.hpp"

namespace qc = qavatar_core;

namespace {

// A SAC agent after some updates, so that its actor is not at its initialisation.
std::unique_ptr<qc::Sac> trained_agent(int64_t obs_dim, int64_t act_dim) {
  qc::SacConfig c;
  c.hidden_sizes = {64, 32};
  c.batch_size = 16;
  c.learning_starts = 20;
  c.buffer_size = 1000;
  auto sac = std::make_unique<qc::Sac>(c, qc::SacDims{obs_dim, act_dim, 0.99, "t", "r", 1});
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n;
  for (int i = 0; i < 60; ++i) {
    qc::Transition t;
    for (int64_t k = 0; k < obs_dim; ++k) t.observation.push_back(n(rng));
    for (int64_t k = 0; k < act_dim; ++k) t.action.push_back(std::tanh(n(rng)));
    for (int64_t k = 0; k < obs_dim; ++k) t.next_observation.push_back(n(rng));
    t.reward = n(rng);
    sac->observe(t);
    sac->update();
  }
  return sac;
}

TEST(EigenActor, DeterministicActionEqualsTheLibTorchActorTo1e5) {
  auto sac = trained_agent(46, 7);
  ASSERT_GT(sac->n_updates(), 0);
  qc::EigenActor actor(sac->export_actor());
  EXPECT_EQ(actor.obs_dim(), 46);
  EXPECT_EQ(actor.act_dim(), 7);
  std::mt19937_64 rng(5);
  std::normal_distribution<float> n(0.0f, 2.0f);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<float> obs(46);
    for (float& v : obs) v = n(rng);
    std::vector<float> ours(7);
    actor.deterministic(obs.data(), ours.data());
    const std::vector<double> theirs =
        sac->act(std::vector<double>(obs.begin(), obs.end()), /*deterministic=*/true);
    for (int k = 0; k < 7; ++k) worst = std::max(worst, std::abs(ours[k] - theirs[k]));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(EigenActor, SampleWithZeroNoiseIsTheMeanAndNoiseMovesIt) {
  auto sac = trained_agent(5, 2);
  qc::EigenActor actor(sac->export_actor());
  const std::vector<float> obs = {0.1f, -0.3f, 0.7f, 1.2f, -2.0f};
  std::vector<float> mean(2), zero_noise(2), noisy(2);
  actor.deterministic(obs.data(), mean.data());
  const std::vector<float> zero = {0.0f, 0.0f}, big = {3.0f, -3.0f};
  actor.sample(obs.data(), zero.data(), zero_noise.data());
  actor.sample(obs.data(), big.data(), noisy.data());
  for (int k = 0; k < 2; ++k) {
    EXPECT_FLOAT_EQ(zero_noise[k], mean[k]);
    EXPECT_NE(noisy[k], mean[k]);
    EXPECT_LE(std::abs(noisy[k]), 1.0f);
  }
  EXPECT_GT(noisy[0], mean[0]);  // tanh is increasing: +noise moves up, -noise down
  EXPECT_LT(noisy[1], mean[1]);
}

TEST(EigenActor, RefusesLayersThatDoNotChainNamingTheLayer) {
  qc::ActorWeights w = trained_agent(5, 2)->export_actor();
  qc::ActorWeights bad = w;
  bad.layers[1].in = 7;
  try {
    qc::EigenActor a(bad);
    FAIL() << "accepted a layer that does not chain";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("layer 1"), std::string::npos) << e.what();
  }
  bad = w;
  bad.layers.back().bias.pop_back();
  EXPECT_THROW(qc::EigenActor a(bad), std::invalid_argument);
  bad = w;
  bad.act_dim = 3;  // output 4 is not 2 * 3
  EXPECT_THROW(qc::EigenActor a(bad), std::invalid_argument);
}

TEST(PolicyWeights, RoundTripKeepsEveryValueAndBadMessagesAreNamed) {
  const qc::ActorWeights w = trained_agent(5, 2)->export_actor();
  const auto m = qc::to_message(w, 42);
  EXPECT_EQ(m.version(), 42u);
  EXPECT_EQ(m.layer_sizes(), (std::vector<uint32_t>{5, 64, 32, 4}));
  const qc::ActorWeights back = qc::from_message(m);
  ASSERT_EQ(back.layers.size(), w.layers.size());
  for (size_t l = 0; l < w.layers.size(); ++l) {
    EXPECT_EQ(back.layers[l].weight, w.layers[l].weight);
    EXPECT_EQ(back.layers[l].bias, w.layers[l].bias);
  }
  auto expect_refused = [&](qavatar_msgs::msg::PolicyWeights bad, const std::string& words) {
    try {
      qc::from_message(bad);
      FAIL() << "accepted: " << words;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  auto bad = m;
  bad.values().pop_back();
  expect_refused(bad, "values");
  bad = m;
  bad.layer_sizes({5});
  expect_refused(bad, "layer sizes");
  bad = m;
  bad.layer_sizes({5, 64, 32, 5});
  expect_refused(bad, "2 * act_dim");
  bad = m;
  bad.architecture("gru");
  expect_refused(bad, "architecture");
}

}  // namespace
