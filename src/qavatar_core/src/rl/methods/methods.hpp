#pragma once

// The methods' folders, as the registry (registry.cpp) lists them.
#include <vector>

#include "qavatar_core/rl/method.hpp"

namespace qavatar_core {

MethodInfo sac_method();  // sac/
MethodInfo ft_method();   // ft/
std::vector<MethodInfo>
hybrid_critic_methods();  // qavatar/: qavatar, dqt, fixed_alpha, identity_mapping

}  // namespace qavatar_core
