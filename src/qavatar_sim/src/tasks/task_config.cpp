#include "qavatar_sim/tasks/task_config.hpp"

#include <utility>
#include <vector>

#include "qavatar_msgs/config_table.hpp"

namespace qavatar_sim {
namespace {

using qavatar_msgs::ConfigTable;

// The task section (env.* of the verbs, sim_node's own): one table for declare, read and
// validate.
const ConfigTable<TaskConfig>& task_table() {
  using C = TaskConfig;
  const std::vector<std::pair<std::string, PartModel>> parts = {
      {"robosuite", PartModel::kRobosuite}, {"v2", PartModel::kVersion2}};
  static const auto table =
      ConfigTable<C>("task config")
          .range("horizon", &C::horizon, 1, 1000000, "control steps per episode")
          .flag("horizon_is_terminal", &C::horizon_is_terminal,
                "also mark the horizon step terminated (what the paper's code did)")
          .range("initial_noise", &C::initial_noise_rad, 0.0, 0.5, "rest-pose noise sigma, rad")
          .flag("reward_shaping", &C::reward_shaping,
                "dense shaped reward (false: sparse task reward)")
          .range("reward_scale", &C::reward_scale, 1e-9, 1e6, "reward multiplier")
          .text("models_dir", &C::models_dir,
                "MJCF directory (empty: the installed share/qavatar_sim/models)", false)
          .names("arm_controller", &C::arm_controller,
                 {{"robosuite", ArmController::kRobosuite},
                  {"tracking", ArmController::kTracking},
                  {"stiff_clipped", ArmController::kStiffClipped}},
                 "joint-velocity loop: robosuite (its default controller, kp 0.03 x torque "
                 "range: the trained tasks), tracking (kp 3 x range: a real arm's stiff loop) "
                 "or stiff_clipped (task version 2's loop, for ablations)")
          .names("gripper_model", &C::gripper_model, parts,
                 "Door's gripper: robosuite (task version 3) or v2 (task version 2's, for the "
                 "ablation)")
          .names("door_model", &C::door_model, parts,
                 "Door's door: robosuite (door_lock.xml, task version 3) or v2 (task version "
                 "2's, for the ablation)")
          .names("contact_model", &C::contact_model, parts,
                 "contact options: robosuite (elliptic cone, impratio 20, air, self-collision) "
                 "or v2 (pyramidal, impratio 1, no air, no self-collision; for the ablation)");
  return table;
}

}  // namespace

const char* part_model_name(PartModel m) { return m == PartModel::kVersion2 ? "v2" : "robosuite"; }

void validate(const TaskConfig& c) { task_table().validate(c); }

void declare_task_parameters(qavatar_msgs::Parameters& p, const std::string& prefix) {
  task_table().declare(p, prefix);
}

TaskConfig task_config_from_parameters(const qavatar_msgs::Parameters& p,
                                       const std::string& prefix) {
  return task_table().read(p, prefix);
}

}  // namespace qavatar_sim
