#include "qavatar_sim/tasks/task_config.hpp"

#include <cmath>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"

namespace qavatar_sim {
namespace {

constexpr int kMaxHorizon = 1000000;
constexpr double kMaxNoise_rad = 0.5;
constexpr double kMinRewardScale = 1e-9, kMaxRewardScale = 1e6;

PartModel part_model(const qavatar_msgs::Parameters& p, const std::string& key) {
  return p.get<std::string>(key) == "v2" ? PartModel::kVersion2 : PartModel::kRobosuite;
}

}  // namespace

const char* part_model_name(PartModel m) { return m == PartModel::kVersion2 ? "v2" : "robosuite"; }

void validate(const TaskConfig& c) {
  auto fail = [](const std::string& what) {
    throw qavatar_msgs::ConfigError("task config: " + what);
  };
  if (c.horizon < 1 || c.horizon > kMaxHorizon) {
    fail("horizon = " + std::to_string(c.horizon) + " is not in [1, " +
         std::to_string(kMaxHorizon) + "]");
  }
  if (!(c.initial_noise_rad >= 0 && c.initial_noise_rad <= kMaxNoise_rad)) {
    fail("initial_noise = " + std::to_string(c.initial_noise_rad) + " is not in [0, 0.5] rad");
  }
  if (!(c.reward_scale >= kMinRewardScale && c.reward_scale <= kMaxRewardScale)) {
    fail("reward_scale = " + std::to_string(c.reward_scale) + " is not in [1e-9, 1e6]");
  }
}

void declare_task_parameters(qavatar_msgs::Parameters& p, const std::string& prefix) {
  const TaskConfig d;
  p.declare_range(prefix + "horizon", int64_t{d.horizon}, 1, kMaxHorizon,
                  "control steps per episode");
  p.declare(prefix + "horizon_is_terminal", d.horizon_is_terminal,
            "also mark the horizon step terminated (what the paper's code did)");
  p.declare_range(prefix + "initial_noise", d.initial_noise_rad, 0.0, kMaxNoise_rad,
                  "rest-pose noise sigma, rad");
  p.declare(prefix + "reward_shaping", d.reward_shaping,
            "dense shaped reward (false: sparse task reward)");
  p.declare_range(prefix + "reward_scale", d.reward_scale, kMinRewardScale, kMaxRewardScale,
                  "reward multiplier");
  p.declare(prefix + "models_dir", d.models_dir,
            "MJCF directory (empty: the installed share/qavatar_sim/models)");
  p.declare_choice(prefix + "arm_controller", "robosuite",
                   {"robosuite", "tracking", "stiff_clipped"},
                   "joint-velocity loop: robosuite (its default controller, kp 0.03 x torque "
                   "range: the trained tasks), tracking (kp 3 x range: a real arm's stiff loop) "
                   "or stiff_clipped (task version 2's loop, for ablations)");
  p.declare_choice(prefix + "gripper_model", "robosuite", {"robosuite", "v2"},
                   "Door's gripper: robosuite (task version 3) or v2 (task version 2's, for the "
                   "ablation)");
  p.declare_choice(prefix + "door_model", "robosuite", {"robosuite", "v2"},
                   "Door's door: robosuite (door_lock.xml, task version 3) or v2 (task version "
                   "2's, for the ablation)");
  p.declare_choice(prefix + "contact_model", "robosuite", {"robosuite", "v2"},
                   "contact options: robosuite (elliptic cone, impratio 20, air, self-collision) "
                   "or v2 (pyramidal, impratio 1, no air, no self-collision; for the ablation)");
}

TaskConfig task_config_from_parameters(const qavatar_msgs::Parameters& p,
                                       const std::string& prefix) {
  TaskConfig c;
  c.horizon = static_cast<int>(p.get<int64_t>(prefix + "horizon"));
  c.horizon_is_terminal = p.get<bool>(prefix + "horizon_is_terminal");
  c.initial_noise_rad = p.get<double>(prefix + "initial_noise");
  c.reward_shaping = p.get<bool>(prefix + "reward_shaping");
  c.reward_scale = p.get<double>(prefix + "reward_scale");
  c.models_dir = p.get<std::string>(prefix + "models_dir");
  const std::string controller = p.get<std::string>(prefix + "arm_controller");
  c.arm_controller = controller == "tracking"        ? ArmController::kTracking
                     : controller == "stiff_clipped" ? ArmController::kStiffClipped
                                                     : ArmController::kRobosuite;
  c.gripper_model = part_model(p, prefix + "gripper_model");
  c.door_model = part_model(p, prefix + "door_model");
  c.contact_model = part_model(p, prefix + "contact_model");
  validate(c);
  return c;
}

}  // namespace qavatar_sim
