// The policy node's Eigen actor against the LibTorch actor it replaces, and the PolicyWeights
// message both nodes exchange.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "policy_weights.hpp"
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

// The message a hostile peer sent: layer sizes whose value count, summed in size_t, wraps to
// 19 998 (10000*10000+10000 + 10000*(2^32-10000)+(2^32-10000) + (2^32-10000)*(2^32-2)+(2^32-2)
// = 2^64 + 19998), with 19 998 values. Accepted, it had the copy read far past the buffer.
qavatar_msgs::msg::PolicyWeights wrapping_message() {
  qavatar_msgs::msg::PolicyWeights m;
  m.architecture(qc::kActorArchitecture);
  m.layer_sizes({10000u, 10000u, 4294967296u - 10000u, 4294967294u});
  m.values(std::vector<float>(19998, 0.0f));
  return m;
}

std::string refusal(const qavatar_msgs::msg::PolicyWeights& m,
                    const qc::PolicyWeightsLimits& limits = {}) {
  try {
    qc::from_message(m, limits);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

// A message of these layer sizes with every value finite (1.0f), whatever the limits say.
qavatar_msgs::msg::PolicyWeights message_of(const std::vector<uint32_t>& sizes) {
  qavatar_msgs::msg::PolicyWeights m;
  m.architecture(qc::kActorArchitecture);
  m.layer_sizes(sizes);
  size_t n = 0;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) n += size_t{sizes[l]} * sizes[l + 1] + sizes[l + 1];
  m.values(std::vector<float>(n, 1.0f));
  return m;
}

TEST(PolicyWeights, LayerSizesWhoseValueCountWrapsAreRefusedNotCopied) {
  const auto m = wrapping_message();
  // The width bound refuses it first, naming the size ...
  const std::string wide = refusal(m);
  EXPECT_NE(wide.find("layer_sizes[2] is 4294957296, expected 1..65536"), std::string::npos)
      << wide;
  // ... with the width bound lifted, the value count bound (already at layer 0) ...
  qc::PolicyWeightsLimits limits;
  limits.max_layer_width = UINT32_MAX;
  const std::string many = refusal(m, limits);
  EXPECT_NE(many.find("layer 0 (10000x10000): the layer sizes need 100010000 values up to it, "
                      "at most 67108864 allowed"),
            std::string::npos)
      << many;
  // ... and with both lifted, the checked sum: it overflows at layer 2 instead of wrapping.
  limits.max_values = SIZE_MAX;
  const std::string wraps = refusal(m, limits);
  EXPECT_NE(wraps.find("layer 2 (4294967294x4294957296): the value count overflows"),
            std::string::npos)
      << wraps;
}

TEST(PolicyWeights, NanAndInfiniteValuesAreRefusedNamingLayerAndIndex) {
  const auto m = qc::to_message(trained_agent(5, 2)->export_actor(), 1);
  ASSERT_EQ(m.layer_sizes(), (std::vector<uint32_t>{5, 64, 32, 4}));
  ASSERT_NO_THROW(qc::from_message(m));
  auto bad = m;
  bad.values()[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(refusal(bad).find("layer 0 weight 3 is"), std::string::npos) << refusal(bad);
  bad = m;
  bad.values()[5 * 64] = std::numeric_limits<float>::infinity();  // layer 0's first bias
  EXPECT_NE(refusal(bad).find("layer 0 bias 0 is inf"), std::string::npos) << refusal(bad);
  bad = m;
  bad.values().back() = -std::numeric_limits<float>::infinity();  // the last layer's last bias
  EXPECT_NE(refusal(bad).find("layer 2 bias 3 is -inf"), std::string::npos) << refusal(bad);
}

TEST(PolicyWeights, ZeroAndOversizedWidthsAndTooManyLayersAreRefused) {
  // Each with exactly the values its sizes need, so that only the size check can refuse it.
  std::string why = refusal(message_of({5, 0, 32, 4}));
  EXPECT_NE(why.find("layer_sizes[1] is 0, expected 1..65536"), std::string::npos) << why;
  why = refusal(message_of({0, 4, 4}));
  EXPECT_NE(why.find("layer_sizes[0] is 0"), std::string::npos) << why;
  why = refusal(message_of({5, 65537, 4}));
  EXPECT_NE(why.find("layer_sizes[1] is 65537, expected 1..65536"), std::string::npos) << why;
  EXPECT_EQ(refusal(message_of({1, 65536, 2})), "(accepted)");
  why = refusal(message_of(std::vector<uint32_t>(66, 2)));  // 65 layers
  EXPECT_NE(why.find("66 layer sizes, at most 64 layers"), std::string::npos) << why;
  EXPECT_EQ(refusal(message_of(std::vector<uint32_t>(65, 2))), "(accepted)");  // 64 layers
  qc::PolicyWeightsLimits limits;
  limits.max_values = 100;
  why = refusal(message_of({5, 8, 4}), limits);  // 48 + 36 = 84 values: fits
  EXPECT_EQ(why, "(accepted)");
  why = refusal(message_of({5, 16, 4}), limits);  // 96 + 68 = 164 values
  EXPECT_NE(why.find("layer 1 (4x16): the layer sizes need 164 values up to it, at most 100"),
            std::string::npos)
      << why;
}

TEST(PolicyWeights, AValidMessageStillRoundTripsIntoAWorkingActor) {
  const qc::ActorWeights w = trained_agent(5, 2)->export_actor();
  const qc::ActorWeights back = qc::from_message(qc::to_message(w, 7));
  EXPECT_EQ(back.obs_dim, 5);
  EXPECT_EQ(back.act_dim, 2);
  ASSERT_EQ(back.layers.size(), 3u);
  for (size_t l = 0; l < w.layers.size(); ++l) {
    EXPECT_EQ(back.layers[l].in, w.layers[l].in);
    EXPECT_EQ(back.layers[l].out, w.layers[l].out);
    EXPECT_EQ(back.layers[l].weight, w.layers[l].weight);
    EXPECT_EQ(back.layers[l].bias, w.layers[l].bias);
  }
  qc::EigenActor a(w), b(back);
  const std::vector<float> obs = {0.1f, -0.3f, 0.7f, 1.2f, -2.0f};
  std::vector<float> x(2), y(2);
  a.deterministic(obs.data(), x.data());
  b.deterministic(obs.data(), y.data());
  EXPECT_EQ(x, y);
}

}  // namespace
