#pragma once

// SAC hyperparameters (Stable-Baselines3 1.7 defaults, as the QAvatar authors ran them) and
// their ROS-2-style parameter section. No LibTorch.
#include <cstdint>
#include <string>
#include <vector>

#include "qavatar_core/env.hpp"

namespace qavatar_msgs {
class Parameters;
}

namespace qavatar_core {

struct SacConfig {
  double learning_rate = 3e-4;  // Adam, actor, critic and entropy coefficient
  int64_t batch_size = 256;
  int64_t buffer_size = 1000000;                // replay capacity, transitions
  int64_t learning_starts = 100;                // uniform random actions and no updates before
  double tau = 0.005;                           // Polyak coefficient of the target critics
  std::vector<int64_t> hidden_sizes{256, 256};  // actor and each critic
  double ent_coef_init = 1.0;           // initial entropy coefficient (log of it is optimised)
  bool learn_ent_coef = true;           // false: fixed at ent_coef_init
  int64_t train_freq = 1;               // env steps between update rounds
  int64_t gradient_steps = 1;           // gradient steps per round
  bool truncation_is_terminal = false;  // the authors' code bootstrapped neither; SB3 does
  std::string tanh_log_prob = "sb3";    // "sb3": log(1 - tanh^2 + 1e-6); "exact": softplus form
  uint64_t seed = 0;                    // not a parameter: set by the caller (--seed)
};

// Throws qavatar_msgs::ConfigError naming the first bad field.
void validate(const SacConfig& config);

// Declares `<prefix>learning_rate`, `<prefix>batch_size`, ... with SB3 defaults, ranges and
// descriptions, so that a YAML section `sac: {...}` is validated by qavatar_msgs::Parameters
// (unknown key, wrong type or out of range -> ConfigError, exit 2).
void declare_sac_parameters(qavatar_msgs::Parameters& params, const std::string& prefix = "sac.");
// Reads them back and validates (ConfigError).
SacConfig sac_config_from_parameters(const qavatar_msgs::Parameters& params,
                                     const std::string& prefix = "sac.");

// Problem dimensions and discount: from the task, not from the algorithm's config.
struct SacDims {
  int64_t obs_dim = 0;
  int64_t act_dim = 0;
  double gamma = 0.99;
  // The task the model is trained on (recorded in checkpoints; a checkpoint written before
  // tasks had versions reads as version 1).
  std::string task = {};
  std::string robot = {};
  int task_version = 0;
};

// Dims, gamma and task identity of an Env; ConfigError when the action space is not
// [-1, 1]^act_dim (SAC's tanh policy produces normalised actions).
SacDims sac_dims_from_spec(const EnvSpec& spec);

// ConfigError unless a model trained on `trained` fits `spec`: same observation and action
// sizes and, for a versioned task, the same task version. `what` names the model (a path).
void require_compatible(const SacDims& trained, const EnvSpec& spec, const std::string& what);

}  // namespace qavatar_core
