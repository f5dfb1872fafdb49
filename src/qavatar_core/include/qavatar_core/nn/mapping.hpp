#pragma once

// QAvatar's cross-domain mapping m: ONE network of (s_tar, a_tar) giving a latent
// z in (-1, 1)^(ds_src + da_src), decoded by frozen normalizing flows into the source space:
//   state branch  ds_tar -> 128 -> 128, action branch da_tar -> 128 -> 128 (LeakyReLU 0.2),
//   head concat(256) -> 256 -> 256 -> ds_src + da_src (LeakyReLU 0.2), tanh.
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "qavatar_core/nn/torch_api.hpp"

#include "qavatar_core/nn/flat_parameters.hpp"
#include "qavatar_core/nn/flow.hpp"

namespace qavatar_core {

class MappingNetwork {
 public:
  static constexpr int64_t kBranchWidth = 128;
  static constexpr int64_t kHeadWidth = 256;

  MappingNetwork(int64_t target_obs_dim, int64_t target_act_dim, int64_t latent_dim,
                 torch::Generator& init_generator);

  // obs [batch, ds_tar], act [batch, da_tar] -> z [batch, latent_dim]. `frozen`: no gradient
  // reaches the mapping's parameters (inputs still get theirs, e.g. the actor's action).
  torch::Tensor forward(const torch::Tensor& obs, const torch::Tensor& act,
                        bool frozen = false) const;

  int64_t latent_dim() const { return latent_dim_; }
  FlatParameters& parameters() { return params_; }
  const FlatParameters& parameters() const { return params_; }

 private:
  int64_t latent_dim_;
  FlatParameters params_;
};

// Latent -> source (state, action) through the frozen flows: separate state and action flows
// (arm tasks: s = g_s(z_s) de-normalised, a = clip(g_a(z_a), -1, 1)), or one joint (s, a) flow
// de-normalised and split.
class SourceDecoder {
 public:
  static SourceDecoder separate(FittedFlow state, FittedFlow action);
  static SourceDecoder joint(FittedFlow joint, int64_t obs_dim);

  // z [batch, obs_dim + act_dim] -> source obs and action concatenated, [batch, obs + act].
  // Gradients flow to z, never into the flows.
  torch::Tensor decode(const torch::Tensor& z) const;

  int64_t obs_dim() const { return obs_dim_; }
  int64_t act_dim() const { return act_dim_; }
  int64_t latent_dim() const { return obs_dim_ + act_dim_; }
  // The widest coupling network of its flows (their matmuls' size).
  int64_t flow_width() const;

 private:
  SourceDecoder() = default;
  std::vector<FittedFlow> flows_;  // {state, action} or {joint}
  int64_t obs_dim_ = 0;
  int64_t act_dim_ = 0;
};

}  // namespace qavatar_core
