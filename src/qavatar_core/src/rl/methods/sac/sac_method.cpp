// sac: plain SAC in the target domain, no source (the baseline every method is set against).
#include "rl/methods/methods.hpp"

namespace qavatar_core {

namespace {

std::unique_ptr<TrainingMethod> attach_nothing(const QAvatarConfig&, Sac&,
                                               const std::vector<std::string>&) {
  return std::make_unique<TrainingMethod>();
}

}  // namespace

MethodInfo sac_method() {
  return {"sac", "SAC from scratch, no source", false, false, false, &attach_nothing};
}

}  // namespace qavatar_core
