// ft: fine-tuning, the paper's FT baseline. The target's actor and critics start from the
// source networks' hidden-to-hidden layers (targets too); input and output layers stay new,
// since the domains' sizes differ. Then plain SAC.
#include "qavatar_core/nn/flat_parameters.hpp"
#include "qavatar_core/rl/qavatar.hpp"
#include "qavatar_msgs/errors.hpp"
#include "rl/methods/methods.hpp"
#include "rl/sac_internals.hpp"

namespace qavatar_core {

namespace {

using qavatar_msgs::ConfigError;

void init_from_source_hidden_layers(Sac& target, Sac& source) {
  const auto& th = target.config().hidden_sizes;
  if (th != source.config().hidden_sizes || th.size() < 2)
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
  copy_hidden(target.actor().parameters(), source.actor().parameters());
  copy_hidden(target.critic().parameters(), source.critic().parameters());
  target.critic().target_parameters().copy_from(target.critic().parameters());
}

std::unique_ptr<TrainingMethod> attach_ft(const QAvatarConfig&, Sac& target,
                                          const std::vector<std::string>& source_dirs) {
  if (source_dirs.size() != 1)
    throw ConfigError("method 'ft' fine-tunes one source; got " +
                      std::to_string(source_dirs.size()));
  SourceModel source(source_dirs[0], "");
  init_from_source_hidden_layers(target, source.sac());
  return std::make_unique<TrainingMethod>();
}

}  // namespace

MethodInfo ft_method() {
  return {"ft", "fine-tune from the source's hidden layers", true, false, false, &attach_ft};
}

}  // namespace qavatar_core
