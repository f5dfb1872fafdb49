#pragma once

// The settings shared by the arm tasks, and their one parameter declaration: every program
// that builds a task (the train/eval verbs, sim_node) declares and reads them here, so keys,
// defaults and ranges exist once.
#include <string>

#include "qavatar_sim/controllers/joint_velocity_controller.hpp"

namespace qavatar_msgs {
class Parameters;
}

namespace qavatar_sim {

// Which model a part of the task uses: robosuite's (task version 3, the default) or task
// version 2's. For the ablation that switches one version-2 difference at a time (issue 20):
// gripper (models/v2/robotiq85*.xml, panda_gripper*.xml), door (models/v2/door.xml) and
// contact options (pyramidal cone, impratio 1, no air, no self-collision). The fourth
// difference is the controller: arm_controller stiff_clipped.
enum class PartModel { kRobosuite, kVersion2 };

struct TaskConfig {
  int horizon = 1000;               // control steps per episode, then truncation
  bool horizon_is_terminal = true;  // also mark the last step terminated (what the paper's
                                    // code did, robosuite v1.3's done); truncated stays set
  double initial_noise_rad = 0.02;  // sigma of the rest-pose noise
  bool reward_shaping = true;       // false: sparse task reward only
  double reward_scale = 1.0;
  std::string models_dir;  // empty: default_models_dir()
  // "robosuite" (robosuite's default controller: what the tasks and sources are trained with),
  // "tracking" (a stiff loop that tracks its setpoint as a real arm's controller does; for
  // sim_node as a driver stand-in) or "stiff_clipped" (task version 2's loop, for ablations).
  // Not part of the task version: the default is the task.
  ArmController arm_controller = ArmController::kRobosuite;
  PartModel gripper_model = PartModel::kRobosuite;  // Door's gripper (Wipe mounts its tool)
  PartModel door_model = PartModel::kRobosuite;     // Door's door, frame and table
  PartModel contact_model = PartModel::kRobosuite;  // friction cone, impratio, air, self-collision
};

// "robosuite" or "v2".
const char* part_model_name(PartModel m);

// ConfigError naming the first field out of range.
void validate(const TaskConfig& config);

// Declares `<prefix>horizon`, `<prefix>horizon_is_terminal`, `<prefix>initial_noise`,
// `<prefix>reward_shaping`, `<prefix>reward_scale`, `<prefix>models_dir` and
// `<prefix>arm_controller`, `<prefix>gripper_model`, `<prefix>door_model` and
// `<prefix>contact_model` with the defaults above and their ranges.
void declare_task_parameters(qavatar_msgs::Parameters& params, const std::string& prefix);
TaskConfig task_config_from_parameters(const qavatar_msgs::Parameters& params,
                                       const std::string& prefix);

}  // namespace qavatar_sim
