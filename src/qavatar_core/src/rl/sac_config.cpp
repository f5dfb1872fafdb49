#include "qavatar_core/rl/sac_config.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"

namespace qavatar_core {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw qavatar_msgs::ConfigError("SAC config: " + what);
}

std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

void validate(const SacConfig& c) {
  require(std::isfinite(c.learning_rate) && c.learning_rate > 0 && c.learning_rate <= 1,
          "learning_rate = " + num(c.learning_rate) + " is not in (0, 1]");
  require(c.batch_size >= 1 && c.batch_size <= 1000000,
          "batch_size = " + num(c.batch_size) + " is not in [1, 1e6]");
  require(c.buffer_size >= 1 && c.buffer_size <= 100000000,
          "buffer_size = " + num(c.buffer_size) + " is not in [1, 1e8]");
  require(c.learning_starts >= 0, "learning_starts = " + num(c.learning_starts) + " is negative");
  require(std::isfinite(c.tau) && c.tau > 0 && c.tau <= 1,
          "tau = " + num(c.tau) + " is not in (0, 1]");
  require(!c.hidden_sizes.empty(), "hidden_sizes is empty");
  for (int64_t h : c.hidden_sizes) {
    require(h >= 1 && h <= 65536, "hidden_sizes entry " + num(h) + " is not in [1, 65536]");
  }
  require(std::isfinite(c.ent_coef_init) && c.ent_coef_init > 0,
          "ent_coef_init = " + num(c.ent_coef_init) + " is not positive");
  require(c.train_freq >= 1, "train_freq = " + num(c.train_freq) + " is not >= 1");
  require(c.gradient_steps >= 0, "gradient_steps = " + num(c.gradient_steps) + " is negative");
  require(c.tanh_log_prob == "sb3" || c.tanh_log_prob == "exact",
          "tanh_log_prob = '" + c.tanh_log_prob + "' is not one of sb3, exact");
}

void declare_sac_parameters(qavatar_msgs::Parameters& p, const std::string& prefix) {
  const SacConfig d;
  p.declare_range(prefix + "learning_rate", d.learning_rate, 1e-12, 1.0,
                  "Adam learning rate (actor, critic, entropy)");
  p.declare_range(prefix + "batch_size", d.batch_size, 1, 1e6, "minibatch size");
  p.declare_range(prefix + "buffer_size", d.buffer_size, 1, 1e8,
                  "replay buffer capacity (transitions)");
  p.declare_range(prefix + "learning_starts", d.learning_starts, 0, 1e9,
                  "env steps of uniform random actions before the first update");
  p.declare_range(prefix + "tau", d.tau, 1e-9, 1.0, "Polyak coefficient of the target critics");
  p.declare(prefix + "hidden_sizes", d.hidden_sizes,
            "hidden layer widths of the actor and each critic");
  p.declare_range(prefix + "ent_coef_init", d.ent_coef_init, 1e-12, 1e6,
                  "initial entropy coefficient");
  p.declare(prefix + "learn_ent_coef", d.learn_ent_coef,
            "optimise the entropy coefficient (target -|A|)");
  p.declare_range(prefix + "train_freq", d.train_freq, 1, 1e9, "env steps between update rounds");
  p.declare_range(prefix + "gradient_steps", d.gradient_steps, 0, 1e6,
                  "gradient steps per update round");
  p.declare(prefix + "truncation_is_terminal", d.truncation_is_terminal,
            "treat time-limit truncation as terminal (no bootstrap), as the paper's code did");
  p.declare_choice(prefix + "tanh_log_prob", d.tanh_log_prob, {"sb3", "exact"},
                   "tanh correction of log pi: sb3 = log(1 - tanh(u)^2 + 1e-6) as SB3 1.7 (the "
                   "paper's runs), exact = the stable softplus form");
}

SacConfig sac_config_from_parameters(const qavatar_msgs::Parameters& p, const std::string& prefix) {
  SacConfig c;
  c.learning_rate = p.get<double>(prefix + "learning_rate");
  c.batch_size = p.get<int64_t>(prefix + "batch_size");
  c.buffer_size = p.get<int64_t>(prefix + "buffer_size");
  c.learning_starts = p.get<int64_t>(prefix + "learning_starts");
  c.tau = p.get<double>(prefix + "tau");
  c.hidden_sizes = p.get<std::vector<int64_t>>(prefix + "hidden_sizes");
  c.ent_coef_init = p.get<double>(prefix + "ent_coef_init");
  c.learn_ent_coef = p.get<bool>(prefix + "learn_ent_coef");
  c.train_freq = p.get<int64_t>(prefix + "train_freq");
  c.gradient_steps = p.get<int64_t>(prefix + "gradient_steps");
  c.truncation_is_terminal = p.get<bool>(prefix + "truncation_is_terminal");
  c.tanh_log_prob = p.get<std::string>(prefix + "tanh_log_prob");
  for (int64_t h : c.hidden_sizes) {
    if (h < 1 || h > 65536) {
      throw qavatar_msgs::ConfigError(p.source(prefix + "hidden_sizes") + ": parameter '" + prefix +
                                      "hidden_sizes' entry " + num(h) +
                                      " is out of range [1, 65536]");
    }
  }
  validate(c);
  return c;
}

SacDims sac_dims_from_spec(const EnvSpec& spec) {
  const Box& a = spec.action_space;
  if (a.dim() == 0 || spec.observation_space.dim() == 0) {
    throw qavatar_msgs::ConfigError("env " + spec.task + "/" + spec.robot +
                                    ": empty observation or action space");
  }
  for (size_t i = 0; i < a.dim(); ++i) {
    if (a.low.size() != a.dim() || a.high.size() != a.dim() || a.low[i] != -1.0 ||
        a.high[i] != 1.0) {
      throw qavatar_msgs::ConfigError("env " + spec.task + "/" + spec.robot +
                                      ": SAC needs actions in [-1, 1], " + "action '" + a.names[i] +
                                      "' has another range");
    }
  }
  if (!(spec.gamma > 0 && spec.gamma < 1)) {
    throw qavatar_msgs::ConfigError("env " + spec.task + "/" + spec.robot + ": gamma " +
                                    num(spec.gamma) + " is not in (0, 1)");
  }
  return {static_cast<int64_t>(spec.observation_space.dim()),
          static_cast<int64_t>(a.dim()),
          spec.gamma,
          spec.task,
          spec.robot,
          spec.task_version};
}

void require_compatible(const SacDims& trained, const EnvSpec& spec, const std::string& what) {
  const std::string env = spec.task + "/" + spec.robot;
  if (trained.obs_dim != static_cast<int64_t>(spec.observation_space.dim()) ||
      trained.act_dim != static_cast<int64_t>(spec.action_space.dim())) {
    throw qavatar_msgs::ConfigError(what + ": model has obs " + num(trained.obs_dim) + " / act " +
                                    num(trained.act_dim) + ", " + env + " has obs " +
                                    num(spec.observation_space.dim()) + " / act " +
                                    num(spec.action_space.dim()));
  }
  if (spec.task_version != 0 && trained.task_version != spec.task_version) {
    throw qavatar_msgs::ConfigError(what + ": model was trained on " + trained.task + "/" +
                                    trained.robot + " task version " + num(trained.task_version) +
                                    ", this build's " + env + " is task version " +
                                    num(spec.task_version) + " (retrain it on the current task)");
  }
}

}  // namespace qavatar_core
