#pragma once

// ActorWeights <-> the PolicyWeights message, shared by the learner and the policy node.
#include <stdexcept>
#include <string>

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

// std::invalid_argument naming what does not fit: another architecture, fewer than two layer
// sizes, an odd output size, or a value count that does not match the layer sizes.
inline ActorWeights from_message(const qavatar_msgs::msg::PolicyWeights& m) {
  if (m.architecture() != kActorArchitecture) {
    throw std::invalid_argument("architecture '" + m.architecture() + "', expected '" +
                                kActorArchitecture + "'");
  }
  const auto& sizes = m.layer_sizes();
  if (sizes.size() < 2) {
    throw std::invalid_argument(std::to_string(sizes.size()) + " layer sizes, expected >= 2");
  }
  if (sizes.back() % 2 != 0 || sizes.back() == 0) {
    throw std::invalid_argument("output size " + std::to_string(sizes.back()) +
                                " is not 2 * act_dim");
  }
  size_t expected = 0;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) {
    expected += static_cast<size_t>(sizes[l]) * sizes[l + 1] + sizes[l + 1];
  }
  if (m.values().size() != expected) {
    throw std::invalid_argument(std::to_string(m.values().size()) +
                                " values, the layer sizes need " + std::to_string(expected));
  }
  ActorWeights w;
  w.obs_dim = sizes.front();
  w.act_dim = sizes.back() / 2;
  size_t at = 0;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) {
    DenseLayer layer;
    layer.in = sizes[l];
    layer.out = sizes[l + 1];
    const auto* v = m.values().data() + at;
    layer.weight.assign(v, v + layer.in * layer.out);
    layer.bias.assign(v + layer.in * layer.out, v + layer.in * layer.out + layer.out);
    at += static_cast<size_t>(layer.in * layer.out + layer.out);
    w.layers.push_back(std::move(layer));
  }
  return w;
}

}  // namespace qavatar_core
