#include "qavatar_core/rl/qavatar_config.hpp"

#include "qavatar_core/rl/method.hpp"
#include "qavatar_msgs/config_table.hpp"

namespace qavatar_core {

namespace {

std::string methods_help() {
  std::string help = "how the target learns from the source:";
  for (const MethodInfo& m : registered_methods()) help += " " + m.name + " (" + m.summary + ");";
  help.pop_back();
  return help;
}

// The qavatar section (every method's settings): one table for declare, read and validate.
const qavatar_msgs::ConfigTable<QAvatarConfig>& qavatar_table() {
  using C = QAvatarConfig;
  static const auto table =
      qavatar_msgs::ConfigTable<C>("QAvatar config")
          .choice("method", &C::method, method_names, methods_help())
          .range("alpha_interval", &C::alpha_interval, 1, 1e9,
                 "gradient steps between estimates of alpha (N_alpha)")
          .range("alpha_samples", &C::alpha_samples, 1, 1e8,
                 "replay transitions per alpha estimate (all of them when fewer)")
          .range("alpha_chunk", &C::alpha_chunk, 1, 1e7,
                 "rows evaluated at once during an alpha estimate")
          .range("mapping_batch_size", &C::mapping_batch_size, 2, 1e6,
                 "mapping batch: uniform rows plus the newest transition")
          .range("mapping_learning_rate", &C::mapping_learning_rate, 1e-12, 1.0,
                 "AdamW learning rate of the mapping")
          .range("mapping_weight_decay", &C::mapping_weight_decay, 0.0, 1.0,
                 "AdamW weight decay of the mapping")
          .range("fixed_alpha", &C::fixed_alpha, 0.0, 1.0, "alpha of the fixed_alpha method")
          .text("flow_profile", &C::flow_profile,
                "which fitted flows of the source directory to use (qavatar fit-flow --profile)");
  return table;
}

}  // namespace

void validate(const QAvatarConfig& c) { qavatar_table().validate(c); }

void declare_qavatar_parameters(qavatar_msgs::Parameters& p, const std::string& prefix) {
  qavatar_table().declare(p, prefix);
}

QAvatarConfig qavatar_config_from_parameters(const qavatar_msgs::Parameters& p,
                                             const std::string& prefix) {
  return qavatar_table().read(p, prefix);
}

}  // namespace qavatar_core
