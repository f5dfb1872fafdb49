// Builds a small SAC and acts once: the learning library works without the DDS runtime.
#include <cstdio>

#include "qavatar_core/rl/sac.hpp"

int main() {
  qavatar_core::SacConfig config;
  config.hidden_sizes = {8};
  qavatar_core::Sac sac(config, {3, 2, 0.9});
  const auto a = sac.act({0.1, 0.2, 0.3}, true);
  std::printf("core_consumer: action %.4f %.4f\n", a[0], a[1]);
  return a.size() == 2 ? 0 : 1;
}
