#include "qavatar_sim/registry.hpp"

#include <cmath>
#include <sstream>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_sim/tasks/door.hpp"
#include "qavatar_sim/tasks/wipe.hpp"

namespace qavatar_sim {
namespace {

template <typename T>
std::function<std::unique_ptr<SimEnv>(const TaskConfig&)> factory(const std::string& robot) {
  return [robot](const TaskConfig& c) -> std::unique_ptr<SimEnv> {
    return std::make_unique<T>(robot_spec(robot), c);
  };
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

double checked(const EnvConfig& c, const std::string& key, double lo, double hi, bool integer) {
  const double v = c.at(key);
  if (!std::isfinite(v) || v < lo || v > hi || (integer && v != std::floor(v))) {
    std::ostringstream s;
    s << "env config '" << key << "' = " << v << " is out of range (expected " << (integer ? "an integer " : "")
      << lo << " .. " << hi << ")";
    throw qavatar_msgs::ConfigError(s.str());
  }
  return v;
}

}  // namespace

const std::vector<EnvEntry>& env_table() {
  static const std::vector<EnvEntry> kTable = {
      {"door", "panda", 46, 8, factory<DoorEnv>("panda")},
      {"door", "ur5e", 51, 7, factory<DoorEnv>("ur5e")},
      {"wipe", "panda", 37, 7, factory<WipeEnv>("panda")},
      {"wipe", "ur5e", 34, 6, factory<WipeEnv>("ur5e")},
  };
  return kTable;
}

std::vector<std::string> task_names() { return {"door", "wipe"}; }

TaskConfig parse_env_config(const EnvConfig& config) {
  static const std::vector<std::string> kKeys = {"horizon", "horizon_is_terminal", "initial_noise",
                                                 "reward_shaping", "reward_scale"};
  TaskConfig t;
  for (const auto& [key, value] : config) {
    (void)value;
    if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end()) {
      throw qavatar_msgs::ConfigError("unknown env config key '" + key + "' (known: " + joined(kKeys) + ")");
    }
  }
  if (config.count("horizon")) t.horizon = static_cast<int>(checked(config, "horizon", 1, 1e6, true));
  if (config.count("horizon_is_terminal")) t.horizon_is_terminal = checked(config, "horizon_is_terminal", 0, 1, true) != 0;
  if (config.count("initial_noise")) t.initial_noise_rad = checked(config, "initial_noise", 0, 0.5, false);
  if (config.count("reward_shaping")) t.reward_shaping = checked(config, "reward_shaping", 0, 1, true) != 0;
  if (config.count("reward_scale")) {
    t.reward_scale = checked(config, "reward_scale", 0, 1e6, false);
    if (t.reward_scale <= 0) throw qavatar_msgs::ConfigError("env config 'reward_scale' must be > 0");
  }
  return t;
}

std::unique_ptr<SimEnv> make_env(const std::string& task, const std::string& robot, const EnvConfig& config,
                                 const std::string& models_dir) {
  const auto tasks = task_names();
  if (std::find(tasks.begin(), tasks.end(), task) == tasks.end()) {
    throw qavatar_msgs::ConfigError("unknown task '" + task + "' (known: " + joined(tasks) + ")");
  }
  robot_spec(robot);  // throws for an unknown robot, naming the known ones
  TaskConfig c = parse_env_config(config);
  c.models_dir = models_dir;
  for (const auto& e : env_table()) {
    if (e.task == task && e.robot == robot) return e.make(c);
  }
  throw qavatar_msgs::ConfigError("no environment for task '" + task + "' with robot '" + robot + "'");
}

}  // namespace qavatar_sim
