#pragma once

// Soft Actor-Critic (Haarnoja et al. 2018) as in Stable-Baselines3 1.7: twin critics with
// Polyak targets, tanh-Gaussian actor, automatic entropy coefficient (target -|A|), uniform
// random actions for the first learning_starts steps. The interface is LibTorch-free (pimpl)
// so training loops and nodes compile quickly; torch-level access (networks, hooks) is in
// rl/sac_internals.hpp.
//
// A training loop:
//   Sac sac(config, sac_dims_from_spec(env.spec()));
//   obs = env.reset(seed);
//   for each step: a = sac.act(obs); r = env.step(a); sac.observe({obs, a, r.reward,
//     r.observation, r.terminated, r.truncated}); metrics = sac.update(); obs = ...
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "qavatar_core/io/checkpoint.hpp"
#include "qavatar_core/nn/actor_weights.hpp"
#include "qavatar_core/rl/replay_buffer.hpp"
#include "qavatar_core/rl/sac_config.hpp"

namespace qavatar_core {

// name -> value, e.g. "critic_loss", "actor_loss", "entropy_coef", "entropy", "q_mean".
using Metrics = std::map<std::string, double>;

class ActorQHook;
class TanhGaussianActor;
class TwinCritic;

class Sac {
 public:
  // Validates the config (ConfigError). Seeds network init, the noise generator and the
  // sampling RNG from config.seed. Side effect on the whole process: tune_memory_allocator()
  // (glibc keeps freed memory; see blas_backend.hpp), without which every update page-faults.
  Sac(const SacConfig& config, const SacDims& dims);
  ~Sac();
  Sac(const Sac&) = delete;
  Sac& operator=(const Sac&) = delete;

  // Action in [-1, 1]^act_dim for one observation [obs_dim]. deterministic: tanh(mean)
  // (evaluation). Otherwise a sample; uniform random while env_steps() < learning_starts.
  std::vector<double> act(const std::vector<double>& observation, bool deterministic = false);
  // act(observation, true) of the actor as it is now, on a copy of its weights: it may run on
  // another thread while this agent trains on (each call allocates its own tensors).
  std::function<std::vector<double>(const std::vector<double>&)> deterministic_policy_copy() const;
  // Stores a transition and counts an env step.
  void observe(const Transition& transition);
  // One update round when due (SB3: env_steps() > learning_starts and on train_freq): runs
  // gradient_steps gradient steps and returns the last one's metrics; {} when not due.
  Metrics update();
  // One gradient step now, whatever the schedule (needs a non-empty buffer). Metrics:
  // critic_loss, actor_loss, entropy_coef, entropy_coef_loss, entropy, q_mean, q_pi_mean,
  // target_q_mean, log_prob_mean, skipped (0/1), n_updates, n_skipped. A batch or loss with
  // NaN/Inf skips the step (nothing is trained on it) and counts it in n_skipped.
  Metrics train_step();

  // Everything needed to resume exactly; the replay buffer only when asked (it can be GBs).
  void save_checkpoint(const std::string& path, bool include_replay_buffer) const;
  // The same checkpoint as the bytes of its file, taken now, to be written later (on another
  // thread) with write_file_atomically.
  std::string checkpoint_image(bool include_replay_buffer) const;
  // Restores a checkpoint of the same dims, hidden sizes and gamma (else ConfigError naming
  // both sides); the replay buffer too when the file has one. A corrupt file -> CheckpointError
  // and this object is unchanged.
  void load_checkpoint(const std::string& path);
  // The manifest this object would write.
  Manifest manifest() const;

  ActorWeights export_actor() const;

  const SacConfig& config() const;
  const SacDims& dims() const;
  int64_t env_steps() const;
  int64_t n_updates() const;
  int64_t n_skipped() const;
  double entropy_coef() const;

  ReplayBuffer& replay_buffer();
  const ReplayBuffer& replay_buffer() const;
  TanhGaussianActor& actor();
  TwinCritic& critic();
  // QAvatar: a hook that supplies the actor's Q term (hybrid critic) and runs between the
  // critic and actor steps. nullptr restores plain SAC.
  void set_actor_q_hook(std::shared_ptr<ActorQHook> hook);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads the manifest of a SAC checkpoint and builds a Sac with its dims, hidden sizes and
// gamma, then loads it (for evaluation and as a frozen source).
std::unique_ptr<Sac> load_sac(const std::string& path, SacConfig config = {});

}  // namespace qavatar_core
