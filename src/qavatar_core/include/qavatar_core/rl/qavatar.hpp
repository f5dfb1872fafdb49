#pragma once

// Practical QAvatar (the paper's Algorithm 2): SAC in the target domain whose actor maximises a
// hybrid critic (1 - α) Q_tar + α Q_src(m(s, a)), with a learned cross-domain mapping m trained
// by the semi-gradient cross-domain Bellman loss, and α = ε_td / (ε_td + ε_cd) re-estimated from
// the replay buffer every alpha_interval gradient steps. Several sources: one mapping and one α_i
// each. The interface is LibTorch-free; the work happens in SAC's actor-Q hook, per gradient
// step in the published order: entropy, target critics (SAC), mapping, α, actor.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "qavatar_core/rl/sac.hpp"

namespace qavatar_msgs {
class Parameters;
}

namespace qavatar_core {

// How the target learns from the sources:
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
// The methods that need a source directory / its flows / a hybrid critic.
bool method_uses_source(const std::string& method);
bool method_uses_flows(const std::string& method);
bool method_uses_hybrid_critic(const std::string& method);

void declare_qavatar_parameters(qavatar_msgs::Parameters& params,
                                const std::string& prefix = "qavatar.");
QAvatarConfig qavatar_config_from_parameters(const qavatar_msgs::Parameters& params,
                                             const std::string& prefix = "qavatar.");

// A shipped source directory: manifest.yaml, the SAC checkpoint, and (after `qavatar fit-flow`)
// the fitted flows of one or more profiles.
struct SourceManifest {
  std::string dir;
  std::string manifest_path;
  std::string task;
  std::string robot;
  int task_version = 0;
  int64_t obs_dim = 0;
  int64_t act_dim = 0;
  std::string checkpoint;  // path
};
// ConfigError naming the file and the field when the manifest is missing, unreadable or lacks
// a field, or its dims disagree with the checkpoint's manifest.
SourceManifest read_source_manifest(const std::string& dir);

class SourceModelImpl;
// A frozen source: its SAC (critic and actor) and, when loaded with flows, their decoder.
class SourceModel {
 public:
  // `flow_profile` empty: no flows (identity mapping, FT). Otherwise the profile's flows must be
  // in the manifest and their files must fit the source's dims (ConfigError naming the file
  // and both sides).
  SourceModel(const std::string& dir, const std::string& flow_profile);
  ~SourceModel();
  SourceModel(SourceModel&&) noexcept;
  SourceModel& operator=(SourceModel&&) noexcept;

  const SourceManifest& manifest() const;
  Sac& sac();
  const Sac& sac() const;
  SourceModelImpl& impl() { return *impl_; }

 private:
  std::unique_ptr<SourceModelImpl> impl_;
};

class QAvatarHook;
// Attaches QAvatar to a target SAC for the lifetime of this object (sets the actor-Q hook;
// checkpoints of the SAC then hold the mappings, their optimisers and α). `method` must use a
// hybrid critic. The sources are frozen.
class QAvatar {
 public:
  QAvatar(const QAvatarConfig& config, Sac& target, std::vector<SourceModel> sources);
  ~QAvatar();
  QAvatar(const QAvatar&) = delete;
  QAvatar& operator=(const QAvatar&) = delete;

  // α_i per source (0 before the first estimate), and the latest error estimates.
  std::vector<double> alphas() const;
  double eps_td() const;
  std::vector<double> eps_cd() const;
  int64_t alpha_estimates() const;
  int64_t mapping_skipped() const;
  // Keys QAvatar adds to the update metrics: alpha, eps_td, eps_cd, mapping_loss (and per
  // source alpha_<i>, eps_cd_<i>, mapping_loss_<i> when there are several).
  static std::vector<std::string> metric_keys(size_t sources);
  QAvatarHook& hook() { return *hook_; }

 private:
  Sac& target_;
  std::shared_ptr<QAvatarHook> hook_;
};

// FT: copies the source networks' hidden-to-hidden layer into the target's actor and critics
// (targets too); input and output layers stay new. ConfigError unless both have the same
// hidden sizes with at least two hidden layers.
void init_from_source_hidden_layers(Sac& target, const Sac& source);

// Sets `target` up for `config.method` with the given source directories, the same way for
// the in-process `qavatar transfer` and the learner node: `ft` initialises from the one
// source, the hybrid-critic methods attach a QAvatar (returned; it must outlive training),
// `sac` leaves the target as it is. `extra_metrics` gets the trainer's extra metric keys.
// ConfigError when the method needs sources it was not given.
std::unique_ptr<QAvatar> attach_method(const QAvatarConfig& config, Sac& target,
                                       const std::vector<std::string>& source_dirs,
                                       std::vector<std::string>* extra_metrics);

}  // namespace qavatar_core
