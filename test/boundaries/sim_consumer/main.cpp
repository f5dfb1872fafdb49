// Steps a Door/UR5e env once: the simulator library works on its own.
#include <cstdio>

#include "qavatar_sim/registry.hpp"

int main() {
  auto env = qavatar_sim::make_env("door", "ur5e", {});
  env->reset(0);
  const auto r = env->step(std::vector<double>(env->spec().action_space.dim(), 0.0));
  std::printf("sim_consumer: door/ur5e obs %zu, reward %.4f\n", r.observation.size(), r.reward);
  return r.observation.size() == 51 ? 0 : 1;
}
