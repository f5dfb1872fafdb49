// `qavatar envs [--json]`: every simulated task/robot pair with its observation and action
// sizes (built from the models, so a broken model shows here). Exit 2 on bad usage.
#include <nlohmann/json.hpp>

#include <cstring>
#include <iostream>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_sim/registry.hpp"

int main(int argc, char** argv) {
  return qavatar_msgs::guarded_main("qavatar envs", [&] {
    bool json = false;
    for (int i = 1; i < argc; ++i) {
      if (std::strcmp(argv[i], "--json") == 0) {
        json = true;
      } else if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
        std::cout
            << "usage: qavatar envs [--json]\n"
               "Lists every simulated task/robot pair with its observation and action sizes.\n"
               "  --json   one JSON array instead of a table\n";
        return 0;
      } else {
        throw qavatar_msgs::ConfigError(std::string("unknown argument '") + argv[i] +
                                        "' (try --help)");
      }
    }
    if (json)
      std::cout << "[";
    else
      std::cout << "task  robot  obs  act  horizon  control_hz\n";
    bool first = true;
    for (const auto& e : qavatar_sim::env_table()) {
      const auto env = e.make(qavatar_sim::TaskConfig{});
      const auto& s = env->spec();
      if (json) {
        const nlohmann::ordered_json row = {{"task", s.task},
                                            {"robot", s.robot},
                                            {"obs_dim", s.observation_space.dim()},
                                            {"act_dim", s.action_space.dim()},
                                            {"horizon", s.horizon},
                                            {"control_hz", 1.0 / s.control_period_s}};
        std::cout << (first ? "" : ",") << "\n  " << row.dump();
      } else {
        std::cout << s.task << "  " << s.robot << (s.robot.size() < 5 ? "   " : "  ")
                  << s.observation_space.dim() << "   " << s.action_space.dim() << "    "
                  << s.horizon << "     " << 1.0 / s.control_period_s << "\n";
      }
      first = false;
    }
    if (json) std::cout << "\n]\n";
    return 0;
  });
}
