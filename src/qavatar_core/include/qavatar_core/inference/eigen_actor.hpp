#pragma once

// The policy node's actor: the tanh-Gaussian MLP of nn/tanh_gaussian_actor.hpp evaluated with
// Eigen on one observation, without LibTorch and without allocating after construction (the
// buffers are sized once), so that an action costs microseconds and no page faults.
//
// No Eigen type appears in this header (the network is private to the library), so callers
// need no Eigen flags of their own and the library's build settings stay its own.
#include <cstdint>
#include <memory>

#include "qavatar_core/nn/actor_weights.hpp"

namespace qavatar_core {

class EigenActor {
 public:
  // Validates the layers (each layer's input is the previous one's output, the first takes
  // obs_dim and the last gives 2 * act_dim, weight and bias sizes match): std::invalid_argument
  // naming the layer otherwise.
  explicit EigenActor(const ActorWeights& weights);
  ~EigenActor();
  EigenActor(EigenActor&&) noexcept;
  EigenActor& operator=(EigenActor&&) noexcept;

  int64_t obs_dim() const { return obs_dim_; }
  int64_t act_dim() const { return act_dim_; }

  // tanh(mean): the deterministic (evaluation, deployment) action. obs [obs_dim] -> action
  // [act_dim].
  void deterministic(const float* obs, float* action);
  // tanh(mean + exp(log_std) * noise) with noise [act_dim] standard normal (the caller's RNG).
  void sample(const float* obs, const float* noise, float* action);

 private:
  struct Network;
  int64_t obs_dim_;
  int64_t act_dim_;
  std::unique_ptr<Network> net_;
};

}  // namespace qavatar_core
