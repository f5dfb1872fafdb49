#pragma once

// The settings of the transfer methods (rl/method.hpp), the `qavatar.` parameter section.
#include <cstdint>
#include <string>

namespace qavatar_msgs {
class Parameters;
}

namespace qavatar_core {

// How the target learns from the sources (the registered methods):
//   sac               plain SAC (no source);
//   qavatar           learned mapping through the flows, adaptive α;
//   dqt               learned mapping, α ≡ 1 (the source critic alone drives the actor);
//   fixed_alpha       learned mapping, α ≡ fixed_alpha;
//   identity_mapping  dimensions padded/truncated straight into the source space (no flow, no
//                     training; the paper's PAR-style baseline), adaptive α;
//   ft                SAC initialised from the source networks' hidden layer (new input and
//                     output layers), no hybrid critic.
struct QAvatarConfig {
  std::string method = "qavatar";
  int64_t alpha_interval = 1000;        // N_α, gradient steps between α estimates
  int64_t alpha_samples = 100000;       // replay transitions per estimate (fewer: all of them)
  int64_t alpha_chunk = 4096;           // evaluated in chunks of this many, without gradient
  int64_t mapping_batch_size = 256;     // uniform rows plus the newest transition
  double mapping_learning_rate = 1e-4;  // AdamW
  double mapping_weight_decay = 0.01;
  double fixed_alpha = 0.5;            // method fixed_alpha only
  std::string flow_profile = "paper";  // which fitted flows of the source directories
  uint64_t seed = 0;                   // not a parameter: set by the caller
};

void validate(const QAvatarConfig& config);

void declare_qavatar_parameters(qavatar_msgs::Parameters& params,
                                const std::string& prefix = "qavatar.");
QAvatarConfig qavatar_config_from_parameters(const qavatar_msgs::Parameters& params,
                                             const std::string& prefix = "qavatar.");

}  // namespace qavatar_core
