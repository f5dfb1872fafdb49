#pragma once

// One table of every simulated environment, and make_env() to build one by name.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "qavatar_sim/tasks/sim_env.hpp"

namespace qavatar_sim {

// Numeric settings by name (booleans as 0/1). Known keys and ranges:
//   horizon              integer 1..1000000   (default 1000)
//   horizon_is_terminal  0 or 1               (default 0)
//   initial_noise        0..0.5 rad           (default 0.02)
//   reward_shaping       0 or 1               (default 1)
//   reward_scale         > 0 .. 1e6           (default 1)
using EnvConfig = std::map<std::string, double>;

struct EnvEntry {
  std::string task;
  std::string robot;
  size_t observation_dim;  // the reference sizes (tasks_and_robots.md section 1)
  size_t action_dim;
  std::function<std::unique_ptr<SimEnv>(const TaskConfig&)> make;
};

// Every task/robot pair, in a fixed order.
const std::vector<EnvEntry>& env_table();
std::vector<std::string> task_names();

// Validates `config` into a TaskConfig; throws qavatar_msgs::ConfigError naming the key (unknown
// key, out of range, not an integer/boolean).
TaskConfig parse_env_config(const EnvConfig& config);

// Builds task/robot. Throws qavatar_msgs::ConfigError for an unknown task or robot (naming it
// and the known ones), a bad config value, or a missing/invalid MJCF file. models_dir empty:
// default_models_dir().
std::unique_ptr<SimEnv> make_env(const std::string& task, const std::string& robot,
                                 const EnvConfig& config = {}, const std::string& models_dir = "");

}  // namespace qavatar_sim
