#include "qavatar_core/rl/sac_config.hpp"

#include <sstream>

#include "qavatar_msgs/config_table.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"

namespace qavatar_core {

namespace {

std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// The SAC section: one table for declare, read and validate.
const qavatar_msgs::ConfigTable<SacConfig>& sac_table() {
  using C = SacConfig;
  static const auto table =
      qavatar_msgs::ConfigTable<C>("SAC config")
          .range("learning_rate", &C::learning_rate, 1e-12, 1.0,
                 "Adam learning rate (actor, critic, entropy)")
          .range("batch_size", &C::batch_size, 1, 1e6, "minibatch size")
          .range("buffer_size", &C::buffer_size, 1, 1e8, "replay buffer capacity (transitions)")
          .range("learning_starts", &C::learning_starts, 0, 1e9,
                 "env steps of uniform random actions before the first update")
          .range("tau", &C::tau, 1e-9, 1.0, "Polyak coefficient of the target critics")
          .list("hidden_sizes", &C::hidden_sizes, 1, 65536,
                "hidden layer widths of the actor and each critic")
          .range("ent_coef_init", &C::ent_coef_init, 1e-12, 1e6, "initial entropy coefficient")
          .flag("learn_ent_coef", &C::learn_ent_coef,
                "optimise the entropy coefficient (target -|A|)")
          .range("train_freq", &C::train_freq, 1, 1e9, "env steps between update rounds")
          .range("gradient_steps", &C::gradient_steps, 0, 1e6, "gradient steps per update round")
          .flag("truncation_is_terminal", &C::truncation_is_terminal,
                "treat time-limit truncation as terminal (no bootstrap), as the paper's code did")
          .choice(
              "tanh_log_prob", &C::tanh_log_prob,
              [] {
                return std::vector<std::string>{"sb3", "exact"};
              },
              "tanh correction of log pi: sb3 = log(1 - tanh(u)^2 + 1e-6) as SB3 1.7 (the "
              "paper's runs), exact = the stable softplus form");
  return table;
}

}  // namespace

void validate(const SacConfig& c) { sac_table().validate(c); }

void declare_sac_parameters(qavatar_msgs::Parameters& p, const std::string& prefix) {
  sac_table().declare(p, prefix);
}

SacConfig sac_config_from_parameters(const qavatar_msgs::Parameters& p, const std::string& prefix) {
  return sac_table().read(p, prefix);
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
