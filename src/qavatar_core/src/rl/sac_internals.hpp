#pragma once

// Torch-level pieces of SAC for algorithms built on it (QAvatar's hybrid critic).
#include "qavatar_core/nn/torch_api.hpp"

#include "qavatar_core/io/state_list.hpp"
#include "qavatar_core/nn/tanh_gaussian_actor.hpp"
#include "qavatar_core/nn/twin_critic.hpp"
#include "qavatar_core/rl/sac.hpp"

namespace qavatar_core {

// Views of one sampled batch (rows laid out as BatchLayout); valid during one gradient step.
struct SacBatch {
  torch::Tensor obs;       // [batch, obs_dim] float32
  torch::Tensor action;    // [batch, act_dim] float32
  torch::Tensor obs_act;   // [batch, obs_dim + act_dim] float32 (obs then action)
  torch::Tensor reward;    // [batch] float32
  torch::Tensor mask;      // [batch] float32, 1 - done
  torch::Tensor next_obs;  // [batch, obs_dim] float32
};

class ActorQHook {
 public:
  virtual ~ActorQHook() = default;
  // Work that shares nothing with SAC's critic step (QAvatar's mapping updates: their own
  // parameters, optimiser, batches and generator; they read the actor, which the critic step
  // does not change). Right after the critic step, or, on two or more compute threads when
  // runs_beside_critic_step(), on a second thread while the critic steps; either way before
  // after_critic_step and with the same result (also when the critic step is skipped).
  virtual void beside_critic_step() {}
  virtual bool runs_beside_critic_step() const { return false; }
  // After the critic step (and beside_critic_step), before the actor loss (e.g. QAvatar's α).
  // May add entries to `metrics`.
  virtual void after_critic_step(const SacBatch& batch, Metrics& metrics) {
    (void)batch;
    (void)metrics;
  }
  // The Q term the actor maximises, [batch] float32, keeping the graph through `actions`
  // [batch, act_dim]; `q_min` [batch] is min_j Q_j(s, a) of SAC's own critic (its parameters
  // receive no gradient). Plain SAC returns q_min.
  virtual torch::Tensor actor_q(const SacBatch& batch, const torch::Tensor& actions,
                                const torch::Tensor& q_min) = 0;
  // The hook's own state in the agent's checkpoints (e.g. the mapping and its optimiser), and
  // what it adds to their manifest. A checkpoint is then resumable only with the same hook.
  virtual void add_state(StateList& list) { (void)list; }
  virtual void add_manifest(Manifest& manifest) const { (void)manifest; }
};

}  // namespace qavatar_core
