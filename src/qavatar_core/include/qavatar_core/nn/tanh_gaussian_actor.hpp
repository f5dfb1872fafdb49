#pragma once

// SAC's actor: an MLP gives the mean and log-std of a diagonal Gaussian over pre-squash
// actions u; the action is a = tanh(u) in (-1, 1)^act_dim.
#include <cstdint>
#include <vector>

#include "qavatar_core/nn/torch_api.hpp"

#include "qavatar_core/nn/mlp.hpp"

namespace qavatar_core {

constexpr double kLogStdMin = -20.0;
constexpr double kLogStdMax = 2.0;

// How the tanh change of variables enters log pi:
//   kSb3:   log(1 - tanh(u)^2 + 1e-6), as Stable-Baselines3 1.7 computes it (the paper's
//           sources and baselines were trained with it; the 1e-6 caps the correction at
//           ~13.8 per dimension when the action saturates);
//   kExact: log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)), exact and stable for any u.
enum class TanhCorrection { kSb3, kExact };

// log pi(a|s) for a = tanh(u), u ~ N(mean, exp(log_std)^2), summed over action dims:
//   sum_i [ log N(u_i; mean_i, std_i) - correction(u_i) ]
// u, mean, log_std [batch, act_dim] float32 -> [batch] float32.
torch::Tensor tanh_gaussian_log_prob(const torch::Tensor& u, const torch::Tensor& mean,
                                     const torch::Tensor& log_std,
                                     TanhCorrection correction = TanhCorrection::kSb3);

struct ActorSample {
  torch::Tensor action;    // [batch, act_dim] float32, tanh(u), reparameterised (has grad)
  torch::Tensor log_prob;  // [batch] float32
};

class TanhGaussianActor {
 public:
  // Network: obs_dim -> hidden... -> 2 * act_dim (mean, then log-std), torch.nn.Linear init.
  TanhGaussianActor(int64_t obs_dim, int64_t act_dim, const std::vector<int64_t>& hidden,
                    torch::Generator& init_generator,
                    TanhCorrection correction = TanhCorrection::kSb3);

  // obs [batch, obs_dim] -> mean [batch, act_dim], log_std [batch, act_dim] clamped to
  // [kLogStdMin, kLogStdMax].
  std::pair<torch::Tensor, torch::Tensor> distribution(const torch::Tensor& obs) const;
  // Reparameterised sample a = tanh(mean + std * eps), eps ~ N(0, I) from `generator`.
  ActorSample sample(const torch::Tensor& obs, torch::Generator& generator) const;
  // The same with eps drawn beforehand by noise(rows, generator): the generator's draws in
  // order on one thread, the samples on others, the same values as sample(obs, generator).
  ActorSample sample(const torch::Tensor& obs, const torch::Tensor& eps) const;
  torch::Tensor noise(int64_t rows, torch::Generator& generator) const;
  // tanh(mean): the deterministic (evaluation) action. [batch, act_dim] float32.
  torch::Tensor deterministic(const torch::Tensor& obs) const;
  // The same for an actor's network weights (e.g. a copy taken earlier): an evaluation on
  // another thread then acts exactly as the actor did when the copy was taken.
  static torch::Tensor deterministic(const torch::Tensor& obs,
                                     const std::vector<torch::Tensor>& weights, int64_t act_dim);

  int64_t obs_dim() const { return obs_dim_; }
  int64_t act_dim() const { return act_dim_; }
  const Mlp& network() const { return net_; }
  FlatParameters& parameters() { return net_.parameters(); }
  const FlatParameters& parameters() const { return net_.parameters(); }

 private:
  int64_t obs_dim_;
  int64_t act_dim_;
  TanhCorrection correction_;
  Mlp net_;
};

}  // namespace qavatar_core
