// qavatar export-policy --policy CKPT --out FILE: writes a SAC checkpoint without its replay
// buffer (networks, optimiser states, counters and manifest only), e.g. to ship an early
// training checkpoint as a source model. The replay buffer is training data, never shipped.
#include <iostream>

#include "qavatar_core/rl/sac.hpp"
#include "qavatar_msgs/errors.hpp"
#include "verb_support.hpp"

namespace qm = qavatar_msgs;
using qavatar_bringup::Flag;

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar export-policy", [&] {
    const std::vector<Flag> flags = {
        {"--policy", "policy", true,
         "SAC checkpoint to read (a trainer checkpoint or a best/ model)"},
        {"--out", "out", true, "checkpoint file to write, without the replay buffer"},
    };
    qm::Parameters params("export_policy");
    params.declare("policy", std::string(), "SAC checkpoint to read");
    params.declare("out", std::string(), "checkpoint file to write");
    if (qavatar_bringup::parse_verb_args(params, flags, argc, argv)) {
      std::cout << "usage: qavatar export-policy --policy CKPT --out FILE\n\n"
                << qavatar_bringup::flags_help(flags);
      return 0;
    }
    const auto in = params.get<std::string>("policy");
    const auto out = params.get<std::string>("out");
    if (in.empty() || out.empty()) throw qm::ConfigError("--policy and --out are required");
    auto sac = qavatar_core::load_sac(in);
    sac->save_checkpoint(out, false);
    std::cout << "export-policy: " << in << " (" << sac->env_steps() << " steps) -> " << out
              << "\n";
    return 0;
  });
}
