#include "qavatar_core/rl/qavatar.hpp"

#include <ATen/CPUGeneratorImpl.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <optional>
#include <sstream>

#include "qavatar_core/nn/mapping.hpp"
#include "qavatar_core/rl/qavatar_internals.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"

namespace qavatar_core {

namespace {

using qavatar_msgs::ConfigError;

const std::vector<std::string> kMethods = {"sac",         "qavatar",          "dqt",
                                           "fixed_alpha", "identity_mapping", "ft"};

std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

void require(bool ok, const std::string& what) {
  if (!ok) throw ConfigError("QAvatar config: " + what);
}

}  // namespace

void validate(const QAvatarConfig& c) {
  require(std::find(kMethods.begin(), kMethods.end(), c.method) != kMethods.end(),
          "method = '" + c.method +
              "' is not one of sac, qavatar, dqt, fixed_alpha, identity_mapping, ft");
  require(c.alpha_interval >= 1, "alpha_interval = " + num(c.alpha_interval) + " is not >= 1");
  require(c.alpha_samples >= 1, "alpha_samples = " + num(c.alpha_samples) + " is not >= 1");
  require(c.alpha_chunk >= 1, "alpha_chunk = " + num(c.alpha_chunk) + " is not >= 1");
  require(c.mapping_batch_size >= 2,
          "mapping_batch_size = " + num(c.mapping_batch_size) + " is not >= 2");
  require(std::isfinite(c.mapping_learning_rate) && c.mapping_learning_rate > 0,
          "mapping_learning_rate = " + num(c.mapping_learning_rate) + " is not positive");
  require(std::isfinite(c.mapping_weight_decay) && c.mapping_weight_decay >= 0,
          "mapping_weight_decay = " + num(c.mapping_weight_decay) + " is negative");
  require(std::isfinite(c.fixed_alpha) && c.fixed_alpha >= 0 && c.fixed_alpha <= 1,
          "fixed_alpha = " + num(c.fixed_alpha) + " is not in [0, 1]");
  require(!c.flow_profile.empty(), "flow_profile is empty");
}

bool method_uses_source(const std::string& m) { return m != "sac"; }
bool method_uses_flows(const std::string& m) {
  return m == "qavatar" || m == "dqt" || m == "fixed_alpha";
}
bool method_uses_hybrid_critic(const std::string& m) { return m != "sac" && m != "ft"; }

void declare_qavatar_parameters(qavatar_msgs::Parameters& p, const std::string& prefix) {
  const QAvatarConfig d;
  p.declare_choice(prefix + "method", d.method, kMethods,
                   "how the target learns from the source: sac | qavatar | dqt (alpha = 1) | "
                   "fixed_alpha | identity_mapping (pad/truncate, no flow) | ft (fine-tune)");
  p.declare_range(prefix + "alpha_interval", d.alpha_interval, 1, 1e9,
                  "gradient steps between estimates of alpha (N_alpha)");
  p.declare_range(prefix + "alpha_samples", d.alpha_samples, 1, 1e8,
                  "replay transitions per alpha estimate (all of them when fewer)");
  p.declare_range(prefix + "alpha_chunk", d.alpha_chunk, 1, 1e7,
                  "rows evaluated at once during an alpha estimate");
  p.declare_range(prefix + "mapping_batch_size", d.mapping_batch_size, 2, 1e6,
                  "mapping batch: uniform rows plus the newest transition");
  p.declare_range(prefix + "mapping_learning_rate", d.mapping_learning_rate, 1e-12, 1.0,
                  "AdamW learning rate of the mapping");
  p.declare_range(prefix + "mapping_weight_decay", d.mapping_weight_decay, 0.0, 1.0,
                  "AdamW weight decay of the mapping");
  p.declare_range(prefix + "fixed_alpha", d.fixed_alpha, 0.0, 1.0,
                  "alpha of the fixed_alpha method");
  p.declare(prefix + "flow_profile", d.flow_profile,
            "which fitted flows of the source directory to use (qavatar fit-flow --profile)");
}

QAvatarConfig qavatar_config_from_parameters(const qavatar_msgs::Parameters& p,
                                             const std::string& prefix) {
  QAvatarConfig c;
  c.method = p.get<std::string>(prefix + "method");
  c.alpha_interval = p.get<int64_t>(prefix + "alpha_interval");
  c.alpha_samples = p.get<int64_t>(prefix + "alpha_samples");
  c.alpha_chunk = p.get<int64_t>(prefix + "alpha_chunk");
  c.mapping_batch_size = p.get<int64_t>(prefix + "mapping_batch_size");
  c.mapping_learning_rate = p.get<double>(prefix + "mapping_learning_rate");
  c.mapping_weight_decay = p.get<double>(prefix + "mapping_weight_decay");
  c.fixed_alpha = p.get<double>(prefix + "fixed_alpha");
  c.flow_profile = p.get<std::string>(prefix + "flow_profile");
  validate(c);
  return c;
}

// ---------------------------------------------------------------------------------------------
// Source directories

namespace {

YAML::Node load_yaml(const std::string& path) {
  if (!std::filesystem::exists(path)) throw ConfigError("source manifest " + path + " not found");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError("source manifest " + path + ": " + e.what());
  }
}

template <typename T>
T field(const YAML::Node& node, const std::string& key, const std::string& path) {
  const YAML::Node v = node[key];
  if (!v) throw ConfigError("source manifest " + path + ": missing '" + key + "'");
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError("source manifest " + path + ": '" + key + "' has the wrong type");
  }
}

}  // namespace

SourceManifest read_source_manifest(const std::string& dir) {
  SourceManifest m;
  m.dir = dir;
  m.manifest_path = dir + "/manifest.yaml";
  const YAML::Node y = load_yaml(m.manifest_path);
  m.task = field<std::string>(y, "task", m.manifest_path);
  m.robot = field<std::string>(y, "robot", m.manifest_path);
  m.task_version = field<int>(y, "task_version", m.manifest_path);
  m.obs_dim = field<int64_t>(y, "obs_dim", m.manifest_path);
  m.act_dim = field<int64_t>(y, "act_dim", m.manifest_path);
  m.checkpoint = dir + "/" + field<std::string>(y, "checkpoint", m.manifest_path);
  const Manifest ck = read_checkpoint_manifest(m.checkpoint);
  auto ck_field = [&](const char* key, const std::string& fallback) {
    auto it = ck.find(key);
    return it == ck.end() ? fallback : it->second;
  };
  const std::string ck_dims = ck_field("obs_dim", "?") + "/" + ck_field("act_dim", "?");
  const std::string mf_dims = std::to_string(m.obs_dim) + "/" + std::to_string(m.act_dim);
  if (ck_dims != mf_dims)
    throw ConfigError("source " + dir + ": manifest.yaml says obs/act " + mf_dims + ", " +
                      m.checkpoint + " holds " + ck_dims);
  const std::string ck_version = ck_field("task_version", "1");
  if (ck_version != std::to_string(m.task_version))
    throw ConfigError("source " + dir + ": manifest.yaml says task version " +
                      std::to_string(m.task_version) + ", " + m.checkpoint + " says " + ck_version);
  return m;
}

namespace {

FittedFlow load_profile_flow(const YAML::Node& node, const SourceManifest& m,
                             const std::string& what, int64_t expected_dim) {
  if (!node) throw ConfigError("source manifest " + m.manifest_path + ": no " + what + " flow");
  const std::string file = m.dir + "/" + field<std::string>(node, "file", m.manifest_path);
  if (!std::filesystem::exists(file))
    throw ConfigError("flow " + file + " (" + what + "), named in " + m.manifest_path +
                      ", not found: run qavatar fit-flow --source " + m.dir);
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
  const YAML::Node flows = load_yaml(s.manifest.manifest_path)["flows"];
  if (!flows || !flows[flow_profile])
    throw ConfigError("source " + dir + " has no fitted flows of profile '" + flow_profile +
                      "' in " + s.manifest.manifest_path + ": run qavatar fit-flow --source " +
                      dir + " --profile " + flow_profile);
  const YAML::Node p = flows[flow_profile];
  const std::string kind = field<std::string>(p, "kind", s.manifest.manifest_path);
  if (kind == "separate") {
    s.decoder = SourceDecoder::separate(
        load_profile_flow(p["state"], s.manifest, "state", s.manifest.obs_dim),
        load_profile_flow(p["action"], s.manifest, "action", s.manifest.act_dim));
  } else if (kind == "joint") {
    s.decoder = SourceDecoder::joint(load_profile_flow(p["joint"], s.manifest, "state-action",
                                                       s.manifest.obs_dim + s.manifest.act_dim),
                                     s.manifest.obs_dim);
  } else {
    throw ConfigError("source manifest " + s.manifest.manifest_path + ": flows." + flow_profile +
                      ".kind '" + kind + "' is not separate or joint");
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

std::vector<std::string> QAvatar::metric_keys(size_t sources) {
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

void init_from_source_hidden_layers(Sac& target, const Sac& source) {
  const auto& th = target.config().hidden_sizes;
  const auto& sh = source.config().hidden_sizes;
  if (th != sh || th.size() < 2)
    throw ConfigError("FT: the target's hidden sizes must equal the source's (two or more layers)");
  torch::NoGradGuard no_grad;
  auto copy_hidden = [&](const FlatParameters& to, const FlatParameters& from) {
    // Layers 1 .. hidden_sizes.size() - 1 map hidden to hidden: W, b at 2l, 2l + 1.
    for (size_t layer = 1; layer < th.size(); ++layer) {
      torch::Tensor w = to.frozen()[2 * layer], b = to.frozen()[2 * layer + 1];
      w.copy_(from.frozen()[2 * layer]);
      b.copy_(from.frozen()[2 * layer + 1]);
    }
  };
  Sac& src = const_cast<Sac&>(source);
  copy_hidden(target.actor().parameters(), src.actor().parameters());
  copy_hidden(target.critic().parameters(), src.critic().parameters());
  target.critic().target_parameters().copy_from(target.critic().parameters());
}

std::unique_ptr<QAvatar> attach_method(const QAvatarConfig& config, Sac& target,
                                       const std::vector<std::string>& source_dirs,
                                       std::vector<std::string>* extra_metrics) {
  if (method_uses_source(config.method) && source_dirs.empty())
    throw qavatar_msgs::ConfigError("method '" + config.method + "' needs a source directory");
  if (config.method == "ft") {
    if (source_dirs.size() != 1) {
      throw qavatar_msgs::ConfigError("method 'ft' fine-tunes one source; got " +
                                      std::to_string(source_dirs.size()));
    }
    SourceModel source(source_dirs[0], "");
    init_from_source_hidden_layers(target, source.sac());
    return nullptr;
  }
  if (!method_uses_hybrid_critic(config.method)) return nullptr;
  std::vector<SourceModel> sources;
  const std::string profile = method_uses_flows(config.method) ? config.flow_profile : "";
  for (const std::string& dir : source_dirs) sources.emplace_back(dir, profile);
  auto qavatar = std::make_unique<QAvatar>(config, target, std::move(sources));
  if (extra_metrics) *extra_metrics = QAvatar::metric_keys(source_dirs.size());
  return qavatar;
}

}  // namespace qavatar_core
