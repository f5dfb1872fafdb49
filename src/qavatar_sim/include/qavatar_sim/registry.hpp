#pragma once

// One table of every simulated environment, and make_env() to build one by name.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "qavatar_sim/tasks/sim_env.hpp"

namespace qavatar_sim {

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

// Builds task/robot. Throws qavatar_msgs::ConfigError for an unknown task or robot (naming it
// and the known ones), a config value out of range (validate), or a missing/invalid MJCF file.
// models_dir, when given, overrides config.models_dir (empty: default_models_dir()).
std::unique_ptr<SimEnv> make_env(const std::string& task, const std::string& robot,
                                 const TaskConfig& config = {}, const std::string& models_dir = "");

}  // namespace qavatar_sim
