#include "qavatar_core/rl/qavatar.hpp"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <optional>

#include "qavatar_core/nn/mapping.hpp"
#include "qavatar_msgs/errors.hpp"
#include "rl/methods/methods.hpp"
#include "rl/methods/qavatar/qavatar_internals.hpp"

namespace qavatar_core {

using qavatar_msgs::ConfigError;

// ---------------------------------------------------------------------------------------------
// Source directories

namespace {

FittedFlow load_set_flow(const std::string& file, const std::string& what, int64_t expected_dim) {
  FittedFlow f = load_flow(file);
  if (f.flow.shape().dim != expected_dim)
    throw ConfigError("flow " + file + " (" + what + ") has dim " +
                      std::to_string(f.flow.shape().dim) + ", the source's " + what + " has " +
                      std::to_string(expected_dim));
  return f;
}

}  // namespace

SourceModel::SourceModel(const std::string& dir, const std::string& flow_profile)
    : impl_(std::make_unique<SourceModelImpl>()) {
  SourceModelImpl& s = *impl_;
  s.manifest = read_source_manifest(dir);
  s.sac = load_sac(s.manifest.checkpoint);
  if (flow_profile.empty()) return;
  const FlowSetFiles files = read_flow_set(s.manifest, flow_profile);
  const int64_t obs = s.manifest.obs_dim, act = s.manifest.act_dim;
  if (files.joint) {
    s.decoder =
        SourceDecoder::joint(load_set_flow(files.joint_file, "state-action", obs + act), obs);
  } else {
    s.decoder = SourceDecoder::separate(load_set_flow(files.state, "state", obs),
                                        load_set_flow(files.action, "action", act));
  }
}

SourceModel::~SourceModel() = default;
SourceModel::SourceModel(SourceModel&&) noexcept = default;
SourceModel& SourceModel::operator=(SourceModel&&) noexcept = default;
const SourceManifest& SourceModel::manifest() const { return impl_->manifest; }
Sac& SourceModel::sac() { return *impl_->sac; }
const Sac& SourceModel::sac() const { return *impl_->sac; }

QAvatar::QAvatar(const QAvatarConfig& config, Sac& target, std::vector<SourceModel> sources)
    : target_(target), hook_(std::make_shared<QAvatarHook>(config, target, std::move(sources))) {
  target_.set_actor_q_hook(hook_);
}

QAvatar::~QAvatar() { target_.set_actor_q_hook(nullptr); }

std::vector<double> QAvatar::alphas() const { return hook_->alphas(); }
double QAvatar::eps_td() const { return hook_->eps_td(); }
std::vector<double> QAvatar::eps_cd() const { return hook_->eps_cd(); }
int64_t QAvatar::alpha_estimates() const { return hook_->alpha_estimates(); }
int64_t QAvatar::mapping_skipped() const { return hook_->mapping_skipped(); }

std::vector<std::string> QAvatar::metric_keys() const {
  const size_t sources = alphas().size();
  std::vector<std::string> keys = {"alpha", "eps_td", "eps_cd", "mapping_loss"};
  if (sources > 1) {
    for (size_t i = 0; i < sources; ++i) {
      for (const char* k : {"alpha_", "eps_cd_", "mapping_loss_"}) {
        keys.push_back(k + std::to_string(i));
      }
    }
  }
  return keys;
}

EventLogSpec QAvatar::event_log() const {
  EventLogSpec log{"alpha.csv", "alpha_estimated", {"alpha_estimates"}};
  for (const std::string& key : metric_keys()) {
    if (key.rfind("mapping_loss", 0) != 0) log.keys.push_back(key);
  }
  return log;
}

std::string QAvatar::progress_text(const std::map<std::string, double>& metrics) const {
  auto get = [&](const char* k) {
    auto it = metrics.find(k);
    return it == metrics.end() ? 0.0 : it->second;
  };
  char buf[128];
  std::snprintf(buf, sizeof buf, "  alpha %.3f  eps_td %.4g  eps_cd %.4g", get("alpha"),
                get("eps_td"), get("eps_cd"));
  return buf;
}

// The four hybrid-critic methods of the registry: one algorithm, their mapping and α rules
// in qavatar_internals.hpp (hybrid_variant).
namespace {

std::unique_ptr<TrainingMethod> attach_hybrid(const QAvatarConfig& config, Sac& target,
                                              const std::vector<std::string>& source_dirs) {
  std::vector<SourceModel> sources;
  const std::string profile = find_method(config.method).uses_flows ? config.flow_profile : "";
  for (const std::string& dir : source_dirs) sources.emplace_back(dir, profile);
  return std::make_unique<QAvatar>(config, target, std::move(sources));
}

}  // namespace

std::vector<MethodInfo> hybrid_critic_methods() {
  std::vector<MethodInfo> methods;
  for (const qavatar_detail::HybridVariant& v : qavatar_detail::kHybridVariants)
    methods.push_back({v.name, v.summary, true, v.learned_mapping, true, &attach_hybrid});
  return methods;
}

}  // namespace qavatar_core
