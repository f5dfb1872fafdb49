#pragma once

// The arm face a driver offers (docs/real_arm.md): its topics on each interface and what makes a
// command invalid. Shared by mock_arm_node and `qavatar driver-check`; no MuJoCo, no DDS.
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/topics.hpp"

namespace qavatar_sim::driver_contract {

// qavatar: RobotState on /<ns>/robot_state, normalised Action on /<ns>/action.
// ros2_control: sensor_msgs/JointState on [/<ns>]/joint_states, std_msgs/Float64MultiArray in
// rad/s on [/<ns>]/forward_velocity_controller/commands (the UR ROS 2 driver's topics).
enum class Interface { kQavatar, kRos2Control };

inline std::vector<std::string> interface_names() { return {"qavatar", "ros2_control"}; }

inline Interface interface_from_name(const std::string& name) {
  if (name == "qavatar") return Interface::kQavatar;
  if (name == "ros2_control") return Interface::kRos2Control;
  throw qavatar_msgs::ConfigError("unknown interface '" + name +
                                  "' (known: qavatar, ros2_control)");
}

// Without a command for this many control periods the arm holds (zero joint velocity).
constexpr int kWatchdogPeriods = 2;

struct Topics {
  std::string state;    // ROS 2 name
  std::string command;  // ROS 2 name
};

// `ns` without slashes ("ur5e"); empty: no prefix (ros2_control's /joint_states).
inline Topics topics(Interface interface, const std::string& ns) {
  namespace t = qavatar_msgs::topics;
  if (interface == Interface::kQavatar)
    return {t::name(t::Topic::kRobotState, ns), t::name(t::Topic::kAction, ns)};
  return {t::ros2_joint_states(ns), t::ros2_velocity_commands(ns)};
}

// Why `values` is not a valid command with `dim` values ("" when it is one). A rejected command
// is counted and the arm holds; values out of range are clamped, not rejected.
inline std::string command_problem(const std::vector<double>& values, size_t dim) {
  if (values.size() != dim) {
    return "size " + std::to_string(values.size()) + ", expected " + std::to_string(dim);
  }
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return "non-finite value " + std::to_string(values[i]) + " at index " + std::to_string(i);
    }
  }
  return "";
}

}  // namespace qavatar_sim::driver_contract
