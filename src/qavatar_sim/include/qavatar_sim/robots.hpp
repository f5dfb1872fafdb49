#pragma once

// The two arms as data: model files, joint and actuator names, rest poses and mount heights.
#include <string>
#include <vector>

namespace qavatar_sim {

// A position-servo gripper driven by one normalised command (see GripperController).
struct GripperSpec {
  std::string bodies_file;             // MJCF fragment mounted on the hand/flange
  std::string extras_file;             // actuators / equalities
  std::vector<std::string> joints;     // [g] joints reported in observations
  std::vector<std::string> actuators;  // [k] position servos
  std::vector<double> open_ctrl;       // [k] servo setpoints when fully open (m or rad)
  std::vector<double> closed_ctrl;     // [k] servo setpoints when fully closed
  std::vector<double> open_qpos;       // [g] joint positions when fully open
  std::vector<double> closed_qpos;     // [g] joint positions when fully closed
};

struct RobotSpec {
  std::string name;                    // "panda", "ur5e"
  std::string arm_file;                // models/<arm>.xml
  std::string base_body;               // first arm body (on the pedestal)
  std::string hand_body;               // body whose orientation is eef_quat
  std::vector<std::string> joints;     // [n] arm joints, base to wrist
  std::vector<std::string> actuators;  // [n] torque motors, same order
  std::vector<double> rest_pose;       // [n] rad
  // Height (m) of the arm's base origin above the floor = pedestal height (robosuite's mount).
  double mount_height_m = 0.0;
  GripperSpec gripper;  // used by Door; Wipe mounts the wiping tool instead
};

// "panda" or "ur5e"; throws qavatar_msgs::ConfigError naming the unknown robot and the known ones.
const RobotSpec& robot_spec(const std::string& name);
std::vector<std::string> robot_names();

}  // namespace qavatar_sim
