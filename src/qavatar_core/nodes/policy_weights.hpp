#pragma once

// ActorWeights <-> the PolicyWeights message, shared by the learner and the policy node.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "qavatar_core/nn/actor_weights.hpp"
#include "qavatar_msgs/messages.hpp"

namespace qavatar_core {

inline constexpr const char* kActorArchitecture = "tanh_gaussian_mlp_relu";

inline qavatar_msgs::msg::PolicyWeights to_message(const ActorWeights& w, uint64_t version) {
  qavatar_msgs::msg::PolicyWeights m;
  m.stamp(qavatar_msgs::now_stamp());
  m.version(version);
  m.architecture(kActorArchitecture);
  std::vector<uint32_t> sizes = {static_cast<uint32_t>(w.obs_dim)};
  std::vector<float> values;
  for (const DenseLayer& l : w.layers) {
    sizes.push_back(static_cast<uint32_t>(l.out));
    values.insert(values.end(), l.weight.begin(), l.weight.end());
    values.insert(values.end(), l.bias.begin(), l.bias.end());
  }
  m.layer_sizes(sizes);
  m.values(std::move(values));
  return m;
}

// Bounds on what a PolicyWeights message may describe (a peer's message is untrusted input):
// every layer size (observation, hidden and output width) in [1, kMaxLayerWidth], at most
// kMaxLayers layers, at most kMaxPolicyValues values in all. Far above any actor we train
// (obs 46, hidden 256), far below what would overflow or exhaust memory.
inline constexpr uint32_t kMaxLayerWidth = 1u << 16;
inline constexpr size_t kMaxLayers = 64;
inline constexpr size_t kMaxPolicyValues = size_t{1} << 26;  // 256 MiB of float32

// What from_message accepts; the defaults are the bounds above (tests widen them to reach the
// overflow checks behind them).
struct PolicyWeightsLimits {
  uint32_t max_layer_width = kMaxLayerWidth;
  size_t max_layers = kMaxLayers;
  size_t max_values = kMaxPolicyValues;
};

// std::invalid_argument naming what does not fit: another architecture, fewer than two layer
// sizes or more than limits.max_layers layers, a layer size of 0 or above
// limits.max_layer_width, an odd output size, value counts that overflow or exceed
// limits.max_values, a value count that does not match the layer sizes, or a value that is NaN
// or infinite. Every size and count is checked before it is used.
inline ActorWeights from_message(const qavatar_msgs::msg::PolicyWeights& m,
                                 const PolicyWeightsLimits& limits = {}) {
  if (m.architecture() != kActorArchitecture) {
    throw std::invalid_argument("architecture '" + m.architecture() + "', expected '" +
                                kActorArchitecture + "'");
  }
  const auto& sizes = m.layer_sizes();
  if (sizes.size() < 2) {
    throw std::invalid_argument(std::to_string(sizes.size()) + " layer sizes, expected >= 2");
  }
  if (sizes.size() - 1 > limits.max_layers) {
    throw std::invalid_argument(std::to_string(sizes.size()) + " layer sizes, at most " +
                                std::to_string(limits.max_layers) + " layers allowed");
  }
  for (size_t l = 0; l < sizes.size(); ++l) {
    if (sizes[l] == 0 || sizes[l] > limits.max_layer_width) {
      throw std::invalid_argument("layer_sizes[" + std::to_string(l) + "] is " +
                                  std::to_string(sizes[l]) + ", expected 1.." +
                                  std::to_string(limits.max_layer_width));
    }
  }
  if (sizes.back() % 2 != 0) {
    throw std::invalid_argument("output size " + std::to_string(sizes.back()) +
                                " is not 2 * act_dim");
  }
  // Values per layer (in * out weights + out biases) and in all, each step checked.
  std::vector<size_t> per_layer(sizes.size() - 1);
  size_t expected = 0;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) {
    const size_t in = sizes[l], out = sizes[l + 1];
    size_t weights = 0;
    if (__builtin_mul_overflow(in, out, &weights) ||
        __builtin_add_overflow(weights, out, &per_layer[l]) ||
        __builtin_add_overflow(expected, per_layer[l], &expected)) {
      throw std::invalid_argument("layer " + std::to_string(l) + " (" + std::to_string(out) + "x" +
                                  std::to_string(in) + "): the value count overflows size_t");
    }
    if (expected > limits.max_values) {
      throw std::invalid_argument("layer " + std::to_string(l) + " (" + std::to_string(out) + "x" +
                                  std::to_string(in) + "): the layer sizes need " +
                                  std::to_string(expected) + " values up to it, at most " +
                                  std::to_string(limits.max_values) + " allowed");
    }
  }
  if (m.values().size() != expected) {
    throw std::invalid_argument(std::to_string(m.values().size()) +
                                " values, the layer sizes need " + std::to_string(expected));
  }
  ActorWeights w;
  w.obs_dim = sizes.front();
  w.act_dim = sizes.back() / 2;
  const float* v = m.values().data();
  for (size_t l = 0; l + 1 < sizes.size(); ++l) {
    DenseLayer layer;
    layer.in = sizes[l];
    layer.out = sizes[l + 1];
    const size_t weights = per_layer[l] - sizes[l + 1];
    for (size_t i = 0; i < per_layer[l]; ++i) {
      if (!std::isfinite(v[i])) {
        throw std::invalid_argument(
            "layer " + std::to_string(l) + " " +
            (i < weights ? "weight " + std::to_string(i) : "bias " + std::to_string(i - weights)) +
            " is " + std::to_string(v[i]) + ", expected a finite value");
      }
    }
    layer.weight.assign(v, v + weights);
    layer.bias.assign(v + weights, v + per_layer[l]);
    v += per_layer[l];
    w.layers.push_back(std::move(layer));
  }
  return w;
}

}  // namespace qavatar_core
