#pragma once

// SAC's twin Q networks Q_1, Q_2 (obs, act) -> R and their Polyak-averaged targets. Both
// members are one stacked MLP, so each layer is one batched matmul for the pair.
#include <cstdint>
#include <vector>

#include "qavatar_core/nn/torch_api.hpp"

#include "qavatar_core/nn/mlp.hpp"

namespace qavatar_core {

class TwinCritic {
 public:
  static constexpr int64_t kMembers = 2;

  // Network per member: obs_dim + act_dim -> hidden... -> 1. The target starts as a copy.
  TwinCritic(int64_t obs_dim, int64_t act_dim, const std::vector<int64_t>& hidden,
             torch::Generator& init_generator);

  // obs_act [batch, obs_dim + act_dim] (observation then action) -> [2, batch] float32.
  torch::Tensor q(const torch::Tensor& obs_act) const;
  // As q, but no gradient reaches the critic parameters (used inside the actor loss).
  torch::Tensor q_frozen(const torch::Tensor& obs_act) const;
  // The target networks; call under torch::NoGradGuard.
  torch::Tensor q_target(const torch::Tensor& obs_act) const;
  // obs [batch, obs_dim], act [batch, act_dim] -> [2, batch]; concatenates then calls q.
  torch::Tensor q(const torch::Tensor& obs, const torch::Tensor& act) const;

  // target <- (1 - tau) * target + tau * online (SB3's polyak_update arithmetic).
  void soft_update(double tau);

  int64_t obs_dim() const { return obs_dim_; }
  int64_t act_dim() const { return act_dim_; }
  const Mlp& network() const { return online_; }
  FlatParameters& parameters() { return online_.parameters(); }
  const FlatParameters& parameters() const { return online_.parameters(); }
  FlatParameters& target_parameters() { return target_; }
  const FlatParameters& target_parameters() const { return target_; }

 private:
  int64_t obs_dim_;
  int64_t act_dim_;
  Mlp online_;
  FlatParameters target_;
};

}  // namespace qavatar_core
