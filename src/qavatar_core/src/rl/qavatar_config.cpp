#include "qavatar_core/rl/qavatar_config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "qavatar_core/rl/method.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"

namespace qavatar_core {

namespace {

using qavatar_msgs::ConfigError;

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
  const std::vector<std::string> names = method_names();
  std::string listed;
  for (const std::string& n : names) listed += (listed.empty() ? "" : ", ") + n;
  require(std::find(names.begin(), names.end(), c.method) != names.end(),
          "method = '" + c.method + "' is not one of " + listed);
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

void declare_qavatar_parameters(qavatar_msgs::Parameters& p, const std::string& prefix) {
  const QAvatarConfig d;
  std::string help = "how the target learns from the source:";
  for (const MethodInfo& m : registered_methods()) help += " " + m.name + " (" + m.summary + ");";
  help.pop_back();
  p.declare_choice(prefix + "method", d.method, method_names(), help);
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

}  // namespace qavatar_core
