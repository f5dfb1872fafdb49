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

#include "qavatar_core/rl/method.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "qavatar_core/rl/source_manifest.hpp"

namespace qavatar_core {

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
// hybrid critic (qavatar, dqt, fixed_alpha, identity_mapping). The sources are frozen.
class QAvatar : public TrainingMethod {
 public:
  QAvatar(const QAvatarConfig& config, Sac& target, std::vector<SourceModel> sources);
  ~QAvatar() override;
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
  std::vector<std::string> metric_keys() const override;
  // "  alpha a  eps_td e  eps_cd c"
  std::string progress_text(const std::map<std::string, double>& metrics) const override;
  // alpha.csv: a row per α estimate (the step, the estimate's number, α, ε_td, ε_cd and per
  // source when there are several), what the progress rows' per-interval means hide.
  EventLogSpec event_log() const override;
  QAvatarHook& hook() { return *hook_; }

 private:
  Sac& target_;
  std::shared_ptr<QAvatarHook> hook_;
};

}  // namespace qavatar_core
