#include "qavatar_core/rl/sac.hpp"

#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>

#include <ATen/CPUGeneratorImpl.h>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/io/state_list.hpp"
#include "qavatar_msgs/errors.hpp"
#include "rl/sac_internals.hpp"

namespace qavatar_core {

namespace {

std::string exact(double v) {
  char text[40];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

std::string list_text(const std::vector<int64_t>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

// Adam on one scalar (the log entropy coefficient), torch.optim.Adam arithmetic in double.
struct ScalarAdam {
  double lr = 3e-4, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  double exp_avg = 0, exp_avg_sq = 0;
  int64_t step = 0;
  void apply(double& param, double grad) {
    ++step;
    exp_avg = beta1 * exp_avg + (1 - beta1) * grad;
    exp_avg_sq = beta2 * exp_avg_sq + (1 - beta2) * grad * grad;
    const double bc1 = 1 - std::pow(beta1, static_cast<double>(step));
    const double bc2 = 1 - std::pow(beta2, static_cast<double>(step));
    param -= lr / bc1 * exp_avg / (std::sqrt(exp_avg_sq) / std::sqrt(bc2) + eps);
  }
};

bool finite_sum(const torch::Tensor& t) { return std::isfinite(t.sum().item<double>()); }

}  // namespace

struct Sac::Impl {
  Impl(const SacConfig& c, const SacDims& d)
      : config(c),
        dims(d),
        init_generator(at::detail::createCPUGenerator(c.seed)),
        generator(at::detail::createCPUGenerator(c.seed + 1)),
        rng(c.seed + 2),
        actor(d.obs_dim, d.act_dim, c.hidden_sizes, init_generator,
              c.tanh_log_prob == "exact" ? TanhCorrection::kExact : TanhCorrection::kSb3),
        critic(d.obs_dim, d.act_dim, c.hidden_sizes, init_generator),
        actor_optim(&actor.parameters(), {c.learning_rate}),
        critic_optim(&critic.parameters(), {c.learning_rate}),
        buffer(c.buffer_size, d.obs_dim, d.act_dim, c.truncation_is_terminal),
        log_ent_coef(std::log(c.ent_coef_init)),
        target_entropy(-static_cast<double>(d.act_dim)) {
    ent_optim.lr = c.learning_rate;
    const BatchLayout& l = buffer.layout();
    batch_data = torch::empty({c.batch_size, l.width()}, torch::kFloat32);
    batch.obs = batch_data.narrow(1, l.obs_col(), d.obs_dim);
    batch.action = batch_data.narrow(1, l.action_col(), d.act_dim);
    batch.obs_act = batch_data.narrow(1, l.obs_col(), d.obs_dim + d.act_dim);
    batch.reward = batch_data.select(1, l.reward_col());
    batch.mask = batch_data.select(1, l.mask_col());
    batch.next_obs = batch_data.narrow(1, l.next_obs_col(), d.obs_dim);
    act_obs = torch::empty({1, d.obs_dim}, torch::kFloat32);
  }

  Metrics skipped_metrics(const char* reason_key) {
    ++n_skipped;
    Metrics m{{"skipped", 1.0}, {reason_key, 1.0}};
    m["n_updates"] = static_cast<double>(n_updates);
    m["n_skipped"] = static_cast<double>(n_skipped);
    return m;
  }

  // What the critic step leaves for the actor step; `skipped` names why it was skipped.
  struct CriticStep {
    const char* skipped = nullptr;
    ActorSample pi;  // the actor's sample on the batch's observations, with its graph
    torch::Tensor q, target;
    double log_prob_mean = 0.0, critic_loss = 0.0;
    double ent_coef_loss = 0.0;  // with the coefficient before its step
  };

  // The actor's samples, the soft TD target, the critic's loss and step, and the entropy
  // coefficient's step.
  CriticStep critic_step(double ent_coef) {
    CriticStep c;
    // Actor on the batch's observations (SB3 samples this before the targets).
    c.pi = actor.sample(batch.obs, generator);
    c.log_prob_mean = c.pi.log_prob.detach().mean().item<double>();
    c.ent_coef_loss = -log_ent_coef * (c.log_prob_mean + target_entropy);

    // Soft TD target with the target critics; no graph.
    {
      torch::NoGradGuard no_grad;
      ActorSample next = actor.sample(batch.next_obs, generator);
      torch::Tensor next_q =
          std::get<0>(critic.q_target(torch::cat({batch.next_obs, next.action}, 1)).min(0));
      next_q.sub_(next.log_prob, ent_coef);
      c.target = torch::addcmul(batch.reward, batch.mask, next_q, dims.gamma);  // [batch]
    }

    // Critic: 0.5 * sum_j MSE(Q_j, target) == mean over both members of the squared error.
    c.q = critic.q(batch.obs_act);  // [2, batch]
    torch::Tensor critic_loss = (c.q - c.target).square().mean();
    c.critic_loss = critic_loss.item<double>();
    if (!std::isfinite(c.critic_loss) || !std::isfinite(c.log_prob_mean)) {
      c.skipped = "skipped_nonfinite_loss";
      return c;
    }
    critic.parameters().zero_grad();
    critic_loss.backward();
    if (!finite_sum(critic.parameters().flat_grad())) {
      c.skipped = "skipped_nonfinite_grad";
      return c;
    }
    // Entropy coefficient (SB3 steps it first; it does not affect the losses above).
    if (config.learn_ent_coef) ent_optim.apply(log_ent_coef, -(c.log_prob_mean + target_entropy));
    critic_optim.step();
    return c;
  }

  Metrics train_step() {
    torch::AutoGradMode enable_grad(true);  // also when a caller holds a NoGradGuard
    if (buffer.size() == 0) throw std::logic_error("Sac::train_step: the replay buffer is empty");
    if (!buffer.sample(config.batch_size, rng, batch_data.data_ptr<float>())) {
      return skipped_metrics("skipped_nonfinite_batch");
    }
    const double ent_coef = std::exp(log_ent_coef);
    CriticStep c;
    // Such a hook's matmuls are too small to split: the whole step keeps the BLAS at one
    // thread and the second core runs its work beside the critic step.
    std::optional<BlasThreadsScope> small_gemms;
    if (hook && hook->runs_beside_critic_step() && compute_threads() >= 2) {
      small_gemms.emplace(1);
      run_parts(2, [&](int part) {
        if (part == 0) {
          c = critic_step(ent_coef);
        } else {
          hook->beside_critic_step();
        }
      });
    } else {
      c = critic_step(ent_coef);
      if (hook) hook->beside_critic_step();
    }
    if (c.skipped != nullptr) return skipped_metrics(c.skipped);
    const ActorSample& pi = c.pi;
    const torch::Tensor& q = c.q;
    const torch::Tensor& target = c.target;
    const double log_prob_mean = c.log_prob_mean, critic_loss_value = c.critic_loss;
    const double ent_coef_loss = c.ent_coef_loss;

    Metrics metrics;
    if (hook) hook->after_critic_step(batch, metrics);

    // Actor: gradients flow through the (updated) critic into the actions, not into it.
    torch::Tensor q_pi =
        std::get<0>(critic.q_frozen(torch::cat({batch.obs, pi.action}, 1)).min(0));  // [batch]
    torch::Tensor q_term = hook ? hook->actor_q(batch, pi.action, q_pi) : q_pi;
    torch::Tensor actor_loss = (ent_coef * pi.log_prob - q_term).mean();
    const double actor_loss_value = actor_loss.item<double>();
    bool actor_ok = std::isfinite(actor_loss_value);
    if (actor_ok) {
      actor.parameters().zero_grad();
      actor_loss.backward();
      actor_ok = finite_sum(actor.parameters().flat_grad());
      if (actor_ok) actor_optim.step();
    }
    critic.soft_update(config.tau);
    ++n_updates;
    if (!actor_ok) {
      // The critic and entropy steps were taken on finite values; the actor step was not.
      ++n_skipped;
      metrics["skipped_actor_nonfinite"] = 1.0;
    }
    metrics["skipped"] = actor_ok ? 0.0 : 1.0;
    metrics["critic_loss"] = critic_loss_value;
    metrics["actor_loss"] = actor_loss_value;
    metrics["entropy_coef"] = ent_coef;
    metrics["entropy_coef_loss"] = ent_coef_loss;
    metrics["log_prob_mean"] = log_prob_mean;
    metrics["entropy"] = -log_prob_mean;  // single-sample estimate of the policy entropy
    {
      torch::NoGradGuard no_grad;
      metrics["q_mean"] = q.mean().item<double>();
      metrics["q_pi_mean"] = q_pi.mean().item<double>();
      metrics["target_q_mean"] = target.mean().item<double>();
    }
    metrics["n_updates"] = static_cast<double>(n_updates);
    metrics["n_skipped"] = static_cast<double>(n_skipped);
    return metrics;
  }

  void write_checkpoint(CheckpointWriter& writer, bool include_replay_buffer) {
    Manifest m = manifest();
    m["replay_buffer"] = include_replay_buffer ? "included" : "omitted";
    writer.add("manifest", format_manifest(m));
    state().save(writer);  // (the list binds the state; saving only reads it)
    if (include_replay_buffer) buffer.write_sections(writer);
    writer.commit();
  }

  // Everything a checkpoint holds besides the manifest and the replay buffer, in one list.
  StateList state() {
    StateList l;
    l.tensor("actor.params", actor.parameters().flat());
    add_adam_state(l, "actor.adam", &actor_optim);
    l.tensor("critic.params", critic.parameters().flat());
    l.tensor("critic.target", critic.target_parameters().flat());
    add_adam_state(l, "critic.adam", &critic_optim);
    l.values("entropy", &log_ent_coef, &ent_optim.exp_avg, &ent_optim.exp_avg_sq, &ent_optim.step);
    l.random("rng", &generator, &rng);
    l.values("counters", &env_steps, &n_updates, &n_skipped);
    if (hook) hook->add_state(l);
    return l;
  }

  Manifest manifest() const {
    Manifest m{{"format_version", std::to_string(kCheckpointFormatVersion)},
               {"algorithm", "sac"},
               {"obs_dim", std::to_string(dims.obs_dim)},
               {"act_dim", std::to_string(dims.act_dim)},
               {"hidden_sizes", list_text(config.hidden_sizes)},
               {"gamma", exact(dims.gamma)},
               {"task", dims.task},
               {"robot", dims.robot},
               {"task_version", std::to_string(dims.task_version)},
               {"env_steps", std::to_string(env_steps)},
               {"n_updates", std::to_string(n_updates)},
               {"n_skipped", std::to_string(n_skipped)},
               {"batch_size", std::to_string(config.batch_size)},
               {"learning_rate", exact(config.learning_rate)},
               {"tau", exact(config.tau)},
               {"seed", std::to_string(config.seed)},
               {"replay_buffer_size", std::to_string(buffer.size())}};
    if (hook) hook->add_manifest(m);
    return m;
  }

  SacConfig config;
  SacDims dims;
  torch::Generator init_generator;  // network initialisation only
  torch::Generator generator;       // policy noise (training and acting)
  std::mt19937_64 rng;              // replay sampling and warm-up actions
  TanhGaussianActor actor;
  TwinCritic critic;
  FlatAdam actor_optim;
  FlatAdam critic_optim;
  ReplayBuffer buffer;
  double log_ent_coef;
  ScalarAdam ent_optim;
  double target_entropy;
  int64_t env_steps = 0;
  int64_t n_updates = 0;
  int64_t n_skipped = 0;
  torch::Tensor batch_data;  // [batch, layout.width()] float32, reused every step
  SacBatch batch;            // views of batch_data
  torch::Tensor act_obs;     // [1, obs_dim] float32
  std::shared_ptr<ActorQHook> hook;
};

Sac::Sac(const SacConfig& config, const SacDims& dims) {
  validate(config);
  if (dims.obs_dim <= 0 || dims.act_dim <= 0)
    throw qavatar_msgs::ConfigError("SAC: obs_dim and act_dim must be positive");
  if (!(dims.gamma > 0 && dims.gamma < 1))
    throw qavatar_msgs::ConfigError("SAC: gamma " + exact(dims.gamma) + " is not in (0, 1)");
  tune_memory_allocator();
  impl_ = std::make_unique<Impl>(config, dims);
}

Sac::~Sac() = default;

std::vector<double> Sac::act(const std::vector<double>& observation, bool deterministic) {
  Impl& s = *impl_;
  if (static_cast<int64_t>(observation.size()) != s.dims.obs_dim) {
    throw std::invalid_argument("Sac::act: observation has " + std::to_string(observation.size()) +
                                " values, expected " + std::to_string(s.dims.obs_dim));
  }
  std::vector<double> action(static_cast<size_t>(s.dims.act_dim));
  if (!deterministic && s.env_steps < s.config.learning_starts) {
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    for (double& a : action) a = uniform(s.rng);
    return action;
  }
  torch::NoGradGuard no_grad;
  float* o = s.act_obs.data_ptr<float>();
  for (size_t i = 0; i < observation.size(); ++i) o[i] = static_cast<float>(observation[i]);
  const torch::Tensor a = deterministic ? s.actor.deterministic(s.act_obs)
                                        : s.actor.sample(s.act_obs, s.generator).action;
  const torch::Tensor c = a.contiguous();
  const float* p = c.data_ptr<float>();
  for (size_t i = 0; i < action.size(); ++i) action[i] = p[i];
  return action;
}

void Sac::observe(const Transition& transition) {
  impl_->buffer.add(transition);
  ++impl_->env_steps;
}

Metrics Sac::update() {
  Impl& s = *impl_;
  if (s.env_steps <= s.config.learning_starts || s.env_steps % s.config.train_freq != 0) return {};
  Metrics m;
  for (int64_t i = 0; i < s.config.gradient_steps; ++i) m = s.train_step();
  return m;
}

Metrics Sac::train_step() { return impl_->train_step(); }

Manifest Sac::manifest() const { return impl_->manifest(); }

void Sac::save_checkpoint(const std::string& path, bool include_replay_buffer) const {
  CheckpointWriter writer(path);
  impl_->write_checkpoint(writer, include_replay_buffer);
}

std::string Sac::checkpoint_image(bool include_replay_buffer) const {
  CheckpointWriter writer;
  impl_->write_checkpoint(writer, include_replay_buffer);
  return writer.image();
}

std::function<std::vector<double>(const std::vector<double>&)> Sac::deterministic_policy_copy()
    const {
  const Impl& s = *impl_;
  std::vector<torch::Tensor> weights;
  {
    torch::NoGradGuard no_grad;
    for (const torch::Tensor& p : s.actor.parameters().frozen()) weights.push_back(p.clone());
  }
  const int64_t obs_dim = s.dims.obs_dim, act_dim = s.dims.act_dim;
  return [obs_dim, act_dim, weights](const std::vector<double>& observation) {
    if (static_cast<int64_t>(observation.size()) != obs_dim) {
      throw std::invalid_argument("Sac policy copy: observation has " +
                                  std::to_string(observation.size()) + " values, expected " +
                                  std::to_string(obs_dim));
    }
    torch::NoGradGuard no_grad;  // grad mode is per thread
    torch::Tensor obs = torch::empty({1, obs_dim}, torch::kFloat32);
    float* o = obs.data_ptr<float>();
    for (size_t i = 0; i < observation.size(); ++i) o[i] = static_cast<float>(observation[i]);
    const torch::Tensor a = TanhGaussianActor::deterministic(obs, weights, act_dim).contiguous();
    const float* p = a.data_ptr<float>();
    return std::vector<double>(p, p + a.numel());
  };
}

void Sac::load_checkpoint(const std::string& path) {
  Impl& s = *impl_;
  CheckpointReader reader(path);
  const Manifest found = parse_manifest(reader.section("manifest"));
  const Manifest expected = s.manifest();
  std::string mismatch;
  for (const char* key : {"algorithm", "obs_dim", "act_dim", "hidden_sizes", "gamma"}) {
    auto it = found.find(key);
    const std::string have = it == found.end() ? "(missing)" : it->second;
    if (have != expected.at(key)) {
      mismatch += std::string(mismatch.empty() ? "" : "; ") + key + ": checkpoint " + have +
                  ", expected " + expected.at(key);
    }
  }
  if (!mismatch.empty()) {
    throw qavatar_msgs::ConfigError("checkpoint " + path + " does not match this SAC: " + mismatch);
  }
  // Decode everything (state list and buffer) before changing anything.
  std::optional<ReplayBuffer> buffer;
  if (reader.has("replay.meta")) {
    buffer.emplace(s.config.buffer_size, s.dims.obs_dim, s.dims.act_dim,
                   s.config.truncation_is_terminal);
    buffer->read_sections(reader);
  }
  s.state().load(reader);
  if (buffer) s.buffer = std::move(*buffer);
}

ActorWeights Sac::export_actor() const {
  const Impl& s = *impl_;
  ActorWeights out;
  out.obs_dim = s.dims.obs_dim;
  out.act_dim = s.dims.act_dim;
  const auto& p = s.actor.parameters().frozen();
  for (size_t l = 0; l < p.size() / 2; ++l) {
    const torch::Tensor w = p[2 * l].t().contiguous();  // [out, in]
    const torch::Tensor b = p[2 * l + 1].contiguous();
    DenseLayer layer;
    layer.in = w.size(1);
    layer.out = w.size(0);
    layer.weight.assign(w.data_ptr<float>(), w.data_ptr<float>() + w.numel());
    layer.bias.assign(b.data_ptr<float>(), b.data_ptr<float>() + b.numel());
    out.layers.push_back(std::move(layer));
  }
  return out;
}

const SacConfig& Sac::config() const { return impl_->config; }
const SacDims& Sac::dims() const { return impl_->dims; }
int64_t Sac::env_steps() const { return impl_->env_steps; }
int64_t Sac::n_updates() const { return impl_->n_updates; }
int64_t Sac::n_skipped() const { return impl_->n_skipped; }
double Sac::entropy_coef() const { return std::exp(impl_->log_ent_coef); }
ReplayBuffer& Sac::replay_buffer() { return impl_->buffer; }
const ReplayBuffer& Sac::replay_buffer() const { return impl_->buffer; }
TanhGaussianActor& Sac::actor() { return impl_->actor; }
TwinCritic& Sac::critic() { return impl_->critic; }
void Sac::set_actor_q_hook(std::shared_ptr<ActorQHook> hook) { impl_->hook = std::move(hook); }

std::unique_ptr<Sac> load_sac(const std::string& path, SacConfig config) {
  const Manifest m = read_checkpoint_manifest(path);
  auto field = [&](const char* key) {
    auto it = m.find(key);
    if (it == m.end())
      throw CheckpointError("checkpoint " + path + ": manifest lacks '" + key + "'");
    return it->second;
  };
  if (field("algorithm") != "sac")
    throw qavatar_msgs::ConfigError("checkpoint " + path + " is not a SAC checkpoint");
  SacDims dims{std::stoll(field("obs_dim")), std::stoll(field("act_dim")),
               std::stod(field("gamma"))};
  // Checkpoints written before tasks had versions carry none of these: they are version 1.
  auto optional = [&](const char* key, const std::string& fallback) {
    auto it = m.find(key);
    return it == m.end() ? fallback : it->second;
  };
  dims.task = optional("task", "unknown");
  dims.robot = optional("robot", "unknown");
  dims.task_version = std::stoi(optional("task_version", "1"));
  config.hidden_sizes.clear();
  std::string hidden = field("hidden_sizes");
  for (char& c : hidden) {
    if (c == '[' || c == ']' || c == ',') c = ' ';
  }
  std::istringstream in(hidden);
  for (int64_t h; in >> h;) config.hidden_sizes.push_back(h);
  // A buffer from the file, if any, must fit: size it to what the checkpoint stored.
  auto sac = std::make_unique<Sac>(config, dims);
  sac->load_checkpoint(path);
  return sac;
}

}  // namespace qavatar_core
