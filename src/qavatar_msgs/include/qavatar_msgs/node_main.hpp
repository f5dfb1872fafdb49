#pragma once

// Every node's main, one way: the shutdown signal first (before any DDS thread starts), the
// parameters `declare` declares, the command line applied (--help prints them, exit 0), then
// `run`; errors mapped to exit codes by guarded_main (a ConfigError: exit 2).
#include <functional>
#include <iostream>
#include <string>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_msgs/shutdown.hpp"

namespace qavatar_msgs {

inline int node_main(const std::string& name, int argc, char** argv,
                     const std::function<void(Parameters&)>& declare,
                     const std::function<int(ShutdownSignal&, const Parameters&)>& run) {
  return guarded_main(name, [&] {
    ShutdownSignal shutdown;
    Parameters p(name);
    declare(p);
    if (p.parse_command_line(argc, argv)) {
      std::cout << p.help();
      return kExitSuccess;
    }
    return run(shutdown, p);
  });
}

}  // namespace qavatar_msgs
