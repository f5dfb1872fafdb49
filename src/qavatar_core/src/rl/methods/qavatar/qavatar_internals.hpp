#pragma once

// Torch-level pieces of QAvatar (rl/qavatar.hpp): the actor-Q hook that does the work, and the
// loaded source; private to core (src/), reached by the tests and benchmarks that inspect
// parameters and losses directly.
#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/nn/mapping.hpp"
#include "qavatar_core/rl/qavatar.hpp"
#include "qavatar_msgs/errors.hpp"
#include "rl/sac_internals.hpp"

namespace qavatar_core {

class SourceModelImpl {
 public:
  SourceManifest manifest;
  std::unique_ptr<Sac> sac;
  std::optional<SourceDecoder> decoder;
};

// ---------------------------------------------------------------------------------------------
// The hook

namespace qavatar_detail {

// Per-sample Bellman errors are clamped to [1e-8, 1e8], as the authors' code.
constexpr double kErrorMin = 1e-8;
constexpr double kErrorMax = 1e8;

// The hybrid-critic methods: how each maps the target into the source and sets α.
enum class AlphaRule { kAdaptive, kOne, kFixed };  // ε_td / (ε_td + ε_cd), 1, fixed_alpha
struct HybridVariant {
  const char* name;
  const char* summary;
  bool learned_mapping;  // through the flows; else pad/truncate
  AlphaRule alpha;
};
inline constexpr HybridVariant kHybridVariants[] = {
    {"qavatar", "learned mapping, adaptive alpha", true, AlphaRule::kAdaptive},
    {"dqt", "learned mapping, alpha = 1", true, AlphaRule::kOne},
    {"fixed_alpha", "learned mapping, alpha = fixed_alpha", true, AlphaRule::kFixed},
    {"identity_mapping", "pad/truncate into the source, no flow, adaptive alpha", false,
     AlphaRule::kAdaptive},
};
// ConfigError for a method that has no hybrid critic.
inline const HybridVariant& hybrid_variant(const std::string& method) {
  for (const HybridVariant& v : kHybridVariants)
    if (method == v.name) return v;
  throw qavatar_msgs::ConfigError("QAvatar: method '" + method + "' has no hybrid critic");
}

// Pads with zeros or truncates the columns of x to `dim`.
inline torch::Tensor pad_or_truncate(const torch::Tensor& x, int64_t dim) {
  if (x.size(1) >= dim) return x.narrow(1, 0, dim);
  return torch::cat({x, torch::zeros({x.size(0), dim - x.size(1)}, x.options())}, 1);
}

inline torch::Tensor min_q(const TwinCritic& critic, const torch::Tensor& obs_act) {
  return std::get<0>(critic.q_frozen(obs_act).min(0));
}

}  // namespace qavatar_detail

class QAvatarHook : public ActorQHook {
 public:
  struct Source {
    SourceModel model;
    std::unique_ptr<MappingNetwork> mapping;  // null: pad/truncate
    FlatAdam optim;
    double alpha = 0.0;
    double eps_cd = 0.0;
    double mapping_loss = 0.0;
  };

  QAvatarHook(const QAvatarConfig& config, Sac& target, std::vector<SourceModel> models)
      : config_(config),
        target_(target),
        gamma_(target.dims().gamma),
        init_generator_(at::detail::createCPUGenerator(config.seed + 100)),
        generator_(at::detail::createCPUGenerator(config.seed + 101)),
        rng_(config.seed + 102) {
    validate(config_);
    const qavatar_detail::HybridVariant& variant = qavatar_detail::hybrid_variant(config_.method);
    if (models.empty())
      throw qavatar_msgs::ConfigError("QAvatar: method '" + config_.method + "' needs a source");
    const bool learned = variant.learned_mapping;
    sources_.reserve(models.size());
    for (SourceModel& m : models) {
      Source s{std::move(m), nullptr, {}};
      if (learned) {
        SourceModelImpl& impl = s.model.impl();
        if (!impl.decoder)
          throw qavatar_msgs::ConfigError("QAvatar: source " + impl.manifest.dir +
                                          " was loaded without flows");
        s.mapping = std::make_unique<MappingNetwork>(target.dims().obs_dim, target.dims().act_dim,
                                                     impl.decoder->latent_dim(), init_generator_);
        s.optim = FlatAdam(&s.mapping->parameters(), {config_.mapping_learning_rate, 0.9, 0.999,
                                                      1e-8, config_.mapping_weight_decay});
      }
      sources_.push_back(std::move(s));
    }
    const BatchLayout& l = target.replay_buffer().layout();
    mapping_batch_ = torch::empty({config_.mapping_batch_size, l.width()}, torch::kFloat32);
    // With narrow flows (the `cpu` profile's 64) the matmuls are too small to split: measured
    // on 2 cores, a step took 29.3 ms on one thread, 31.2 with the BLAS on two, 26.4 with the
    // BLAS on one and the mapping updates beside the critic step. With the paper's 256-wide
    // flows the BLAS on two threads pays (69.8 against 77.9 ms) and running beside does not.
    int64_t width = 0;
    for (Source& s : sources_) {
      if (s.mapping) width = std::max(width, s.model.impl().decoder->flow_width());
    }
    beside_ = width > 0 && width < kWideFlow;
    adaptive_ = variant.alpha == qavatar_detail::AlphaRule::kAdaptive;
    if (variant.alpha == qavatar_detail::AlphaRule::kOne) set_fixed_alphas(1.0);
    if (variant.alpha == qavatar_detail::AlphaRule::kFixed) set_fixed_alphas(config_.fixed_alpha);
  }

  // Source obs and action concatenated, for target obs and actions. `train`: gradients reach
  // the mapping's parameters (the mapping loss); otherwise only the inputs get gradients.
  torch::Tensor to_source(Source& s, const torch::Tensor& obs, const torch::Tensor& act,
                          bool train) const {
    if (!s.mapping) {
      return torch::cat({qavatar_detail::pad_or_truncate(obs, s.model.manifest().obs_dim),
                         qavatar_detail::pad_or_truncate(act, s.model.manifest().act_dim)},
                        1);
    }
    return s.model.impl().decoder->decode(s.mapping->forward(obs, act, !train));
  }

  torch::Tensor q_source(Source& s, const torch::Tensor& obs, const torch::Tensor& act,
                         bool train) const {
    return qavatar_detail::min_q(s.model.sac().critic(), to_source(s, obs, act, train));
  }

  bool runs_beside_critic_step() const override { return beside_; }

  void beside_critic_step() override {
    for (Source& s : sources_) {
      if (s.mapping) update_mapping(s);
    }
  }

  void after_critic_step(const SacBatch&, Metrics& metrics) override {
    ++steps_;
    const int64_t estimates = alpha_estimates_;
    if (steps_ % config_.alpha_interval == 0) estimate_alpha();
    report(metrics);
    metrics["alpha_estimated"] = alpha_estimates_ > estimates ? 1.0 : 0.0;  // alpha.csv's rows
  }

  torch::Tensor actor_q(const SacBatch& batch, const torch::Tensor& actions,
                        const torch::Tensor& q_min) override {
    double total = 0.0;
    for (const Source& s : sources_) total += s.alpha;
    if (total == 0.0) return q_min;  // before the first estimate: plain SAC, nothing computed
    torch::Tensor q = (1.0 - total) * q_min;
    for (Source& s : sources_) {
      if (s.alpha != 0.0) q = q + s.alpha * q_source(s, batch.obs, actions, false);
    }
    return q;
  }

  void add_state(StateList& l) override {
    l.values("qavatar.counters", &steps_, &alpha_estimates_, &mapping_skipped_, &eps_td_,
             &alpha_skipped_);
    l.random("qavatar.rng", &generator_, &rng_);
    for (size_t i = 0; i < sources_.size(); ++i) {
      Source& s = sources_[i];
      const std::string p = "qavatar.source" + std::to_string(i);
      l.values(p + ".alpha", &s.alpha, &s.eps_cd, &s.mapping_loss);
      if (s.mapping) {
        l.tensor(p + ".mapping", s.mapping->parameters().flat());
        add_adam_state(l, p + ".mapping_adam", &s.optim);
      }
    }
  }

  void add_manifest(Manifest& m) const override {
    m["method"] = config_.method;
    m["sources"] = std::to_string(sources_.size());
    for (size_t i = 0; i < sources_.size(); ++i) {
      m["source" + std::to_string(i)] = sources_[i].model.manifest().dir;
    }
    m["flow_profile"] = qavatar_detail::hybrid_variant(config_.method).learned_mapping
                            ? config_.flow_profile
                            : "none";
    m["alpha_interval"] = std::to_string(config_.alpha_interval);
  }

  std::vector<double> alphas() const {
    std::vector<double> a;
    for (const Source& s : sources_) a.push_back(s.alpha);
    return a;
  }
  std::vector<double> eps_cd() const {
    std::vector<double> e;
    for (const Source& s : sources_) e.push_back(s.eps_cd);
    return e;
  }
  double eps_td() const { return eps_td_; }
  int64_t alpha_estimates() const { return alpha_estimates_; }
  int64_t mapping_skipped() const { return mapping_skipped_; }
  std::vector<Source>& sources() { return sources_; }
  // One α estimate now (benchmarks time it on its own).
  void estimate_alpha_now() { estimate_alpha(); }
  // The generator of a' in the mapping and α targets (tests check where it stands).
  torch::Generator& generator() { return generator_; }

 private:
  void set_fixed_alphas(double total) {
    for (Source& s : sources_) s.alpha = total / static_cast<double>(sources_.size());
  }

  // Semi-gradient cross-domain Bellman loss on a mapping batch (255 uniform rows + the newest):
  // 0.5 * MSE(min Q_src(m(s, a)), r + γ (1 - d) min Q_src(m(s', a'))), a' ~ π(s'), the target
  // without gradient, no entropy term; only the mapping is stepped.
  void update_mapping(Source& s) {
    const ReplayBuffer& buffer = target_.replay_buffer();
    if (!buffer.sample_with_newest(config_.mapping_batch_size, rng_,
                                   mapping_batch_.data_ptr<float>())) {
      ++mapping_skipped_;
      return;
    }
    const BatchLayout& l = buffer.layout();
    const torch::Tensor obs = mapping_batch_.narrow(1, l.obs_col(), l.obs_dim);
    const torch::Tensor act = mapping_batch_.narrow(1, l.action_col(), l.act_dim);
    const torch::Tensor reward = mapping_batch_.select(1, l.reward_col());
    const torch::Tensor mask = mapping_batch_.select(1, l.mask_col());
    const torch::Tensor next_obs = mapping_batch_.narrow(1, l.next_obs_col(), l.obs_dim);
    torch::Tensor y;
    {
      torch::NoGradGuard no_grad;
      const ActorSample next = target_.actor().sample(next_obs, generator_);
      y = reward + gamma_ * mask * q_source(s, next_obs, next.action, false);
    }
    const torch::Tensor loss = 0.5 * (q_source(s, obs, act, true) - y).square().mean();
    const double value = loss.item<double>();
    if (!std::isfinite(value)) {
      ++mapping_skipped_;
      return;
    }
    s.mapping->parameters().zero_grad();
    loss.backward();
    if (!std::isfinite(s.mapping->parameters().flat_grad().sum().item<double>())) {
      ++mapping_skipped_;
      return;
    }
    s.optim.step();
    s.mapping_loss = value;
  }

  // One α chunk's sums: out[0] = Σ clamped TD errors of the target's critics, out[1 + i] the
  // same with source i's Q_src∘m. `data` rows in BatchLayout, `eps` the chunk's a' noise.
  // Reads only (the actor, critics, mappings, flows): several chunks may run at once.
  void alpha_chunk_sums(const torch::Tensor& data, const torch::Tensor& eps, double* out) {
    const BatchLayout& l = target_.replay_buffer().layout();
    const torch::Tensor obs = data.narrow(1, l.obs_col(), l.obs_dim);
    const torch::Tensor act = data.narrow(1, l.action_col(), l.act_dim);
    const torch::Tensor reward = data.select(1, l.reward_col());
    const torch::Tensor mask = data.select(1, l.mask_col());
    const torch::Tensor next_obs = data.narrow(1, l.next_obs_col(), l.obs_dim);
    const torch::Tensor next_act = target_.actor().sample(next_obs, eps).action;
    const TwinCritic& critic = target_.critic();
    const torch::Tensor td =
        (qavatar_detail::min_q(critic, data.narrow(1, l.obs_col(), l.obs_dim + l.act_dim)) -
         (reward +
          gamma_ * mask * qavatar_detail::min_q(critic, torch::cat({next_obs, next_act}, 1))))
            .abs()
            .clamp(qavatar_detail::kErrorMin, qavatar_detail::kErrorMax);
    out[0] = td.sum().item<double>();
    for (size_t i = 0; i < sources_.size(); ++i) {
      Source& s = sources_[i];  // q_source with train = false only reads it
      const torch::Tensor cd = (q_source(s, obs, act, false) -
                                (reward + gamma_ * mask * q_source(s, next_obs, next_act, false)))
                                   .abs()
                                   .clamp(qavatar_detail::kErrorMin, qavatar_detail::kErrorMax);
      out[1 + i] = cd.sum().item<double>();
    }
  }

  // ε_td = mean |min Q_tar(s, a) - (r + γ(1 - d) min Q_tar(s', a'))| with the online critics,
  // ε_cd the same with Q_src∘m, per-sample errors clamped; over the whole replay buffer, or
  // alpha_samples transitions drawn without replacement from it.
  void estimate_alpha() {
    torch::NoGradGuard no_grad;
    const ReplayBuffer& buffer = target_.replay_buffer();
    const BatchLayout& l = buffer.layout();
    const int64_t n = std::min(buffer.size(), config_.alpha_samples);
    std::vector<int64_t> rows;
    if (n < buffer.size()) {
      rows.resize(static_cast<size_t>(buffer.size()));
      std::iota(rows.begin(), rows.end(), 0);
      for (int64_t i = 0; i < n; ++i) {  // partial Fisher-Yates
        std::uniform_int_distribution<int64_t> pick(i, buffer.size() - 1);
        std::swap(rows[static_cast<size_t>(i)], rows[static_cast<size_t>(pick(rng_))]);
      }
      rows.resize(static_cast<size_t>(n));
    }
    // The chunks' a' noise drawn here in order, the chunks shared among the process's compute
    // threads, their sums added in chunk order: the same doubles on any number of threads.
    const int64_t chunks = (n + config_.alpha_chunk - 1) / config_.alpha_chunk;
    std::vector<torch::Tensor> noise;
    for (int64_t c = 0; c < chunks; ++c) {
      noise.push_back(target_.actor().noise(
          std::min(config_.alpha_chunk, n - c * config_.alpha_chunk), generator_));
    }
    const size_t columns = 1 + sources_.size();  // ε_td's sum, then each source's ε_cd sum
    std::vector<double> sums(static_cast<size_t>(chunks) * columns, 0.0);
    std::vector<uint8_t> copied(static_cast<size_t>(chunks), 1);
    const int parts = static_cast<int>(std::min<int64_t>(compute_threads(), chunks));
    run_parts(parts, [&](int part) {
      torch::NoGradGuard no_grad_here;  // grad mode is per thread
      for (int64_t c = part; c < chunks; c += parts) {
        const int64_t begin = c * config_.alpha_chunk;
        const int64_t count = noise[static_cast<size_t>(c)].size(0);
        torch::Tensor data = torch::empty({count, l.width()}, torch::kFloat32);
        const bool ok =
            rows.empty() ? buffer.copy_rows(begin, count, data.data_ptr<float>())
                         : buffer.copy_rows_at(rows.data() + begin, count, data.data_ptr<float>());
        if (!ok) {
          copied[static_cast<size_t>(c)] = 0;
          continue;
        }
        alpha_chunk_sums(data, noise[static_cast<size_t>(c)],
                         &sums[static_cast<size_t>(c) * columns]);
      }
    });
    if (std::find(copied.begin(), copied.end(), 0) != copied.end()) {
      ++alpha_skipped_;
      return;
    }
    double td_sum = 0.0;
    std::vector<double> cd_sum(sources_.size(), 0.0);
    for (int64_t c = 0; c < chunks; ++c) {
      const double* row = &sums[static_cast<size_t>(c) * columns];
      td_sum += row[0];
      for (size_t i = 0; i < sources_.size(); ++i) cd_sum[i] += row[1 + i];
    }
    const double eps_td = td_sum / static_cast<double>(n);
    std::vector<double> eps_cd(sources_.size());
    bool finite = std::isfinite(eps_td);
    for (size_t i = 0; i < sources_.size(); ++i) {
      eps_cd[i] = cd_sum[i] / static_cast<double>(n);
      finite = finite && std::isfinite(eps_cd[i]);
    }
    if (!finite) {  // keep the previous α; counted
      ++alpha_skipped_;
      return;
    }
    eps_td_ = eps_td;
    for (size_t i = 0; i < sources_.size(); ++i) sources_[i].eps_cd = eps_cd[i];
    ++alpha_estimates_;
    if (!adaptive_) return;
    // α_i = (1/ε_cd,i) / (1/ε_td + Σ_j 1/ε_cd,j); one source: ε_td / (ε_td + ε_cd).
    double denom = 1.0 / eps_td;
    for (double e : eps_cd) denom += 1.0 / e;
    for (size_t i = 0; i < sources_.size(); ++i) sources_[i].alpha = (1.0 / eps_cd[i]) / denom;
  }

  void report(Metrics& m) const {
    double total = 0.0, loss = 0.0, cd = 0.0;
    for (size_t i = 0; i < sources_.size(); ++i) {
      const Source& s = sources_[i];
      total += s.alpha;
      loss += s.mapping_loss;
      cd = i == 0 ? s.eps_cd : std::min(cd, s.eps_cd);
      if (sources_.size() > 1) {
        m["alpha_" + std::to_string(i)] = s.alpha;
        m["eps_cd_" + std::to_string(i)] = s.eps_cd;
        m["mapping_loss_" + std::to_string(i)] = s.mapping_loss;
      }
    }
    m["alpha"] = total;
    m["eps_td"] = eps_td_;
    m["eps_cd"] = cd;
    m["mapping_loss"] = loss / static_cast<double>(sources_.size());
    m["mapping_skipped"] = static_cast<double>(mapping_skipped_);
    m["alpha_estimates"] = static_cast<double>(alpha_estimates_);
  }

  QAvatarConfig config_;
  bool adaptive_ = true;  // α re-estimated (qavatar, identity_mapping), else fixed
  static constexpr int64_t kWideFlow = 256;  // flows this wide split their matmuls well
  bool beside_ = false;                      // the mapping updates run beside the critic step
  Sac& target_;
  double gamma_;
  torch::Generator init_generator_;  // mapping initialisation
  torch::Generator generator_;       // a' ~ π(s') in the mapping and α targets
  std::mt19937_64 rng_;              // mapping batches, α's subsample
  std::vector<Source> sources_;
  torch::Tensor mapping_batch_;
  int64_t steps_ = 0;
  int64_t alpha_estimates_ = 0;
  int64_t mapping_skipped_ = 0;
  int64_t alpha_skipped_ = 0;
  double eps_td_ = 0.0;
};

}  // namespace qavatar_core
