#include "qavatar_sim/registry.hpp"

#include <algorithm>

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

std::unique_ptr<SimEnv> make_env(const std::string& task, const std::string& robot,
                                 const TaskConfig& config, const std::string& models_dir) {
  const auto tasks = task_names();
  if (std::find(tasks.begin(), tasks.end(), task) == tasks.end()) {
    throw qavatar_msgs::ConfigError("unknown task '" + task + "' (known: " + joined(tasks) + ")");
  }
  robot_spec(robot);  // throws for an unknown robot, naming the known ones
  validate(config);
  TaskConfig c = config;
  if (!models_dir.empty()) c.models_dir = models_dir;
  for (const auto& e : env_table()) {
    if (e.task == task && e.robot == robot) return e.make(c);
  }
  throw qavatar_msgs::ConfigError("no environment for task '" + task + "' with robot '" + robot +
                                  "'");
}

}  // namespace qavatar_sim
