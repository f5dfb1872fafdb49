#pragma once

// The two arms as data: model files, joint and actuator names, joint limits, rest poses and
// mount heights. Built as its own library (qavatar_sim::robots, no MuJoCo) so that a real-arm
// driver or a checker can use the same table.
#include <string>
#include <vector>

#include "qavatar_msgs/topics.hpp"

namespace qavatar_sim {

// rad/s per unit of normalised action: the joint-velocity controller's v_des = 0.5 a, a in
// [-1, 1] (robosuite's JOINT_VELOCITY output limits; robosuite_v131.md section 2).
constexpr double kActionVelocityScale = qavatar_msgs::topics::kActionVelocityScale;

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
  std::vector<double> initial_qpos;    // [g] joint positions at every reset (robosuite's)
};

struct RobotSpec {
  std::string name;                    // "panda", "ur5e"
  std::string arm_file;                // models/<arm>.xml
  std::string base_body;               // first arm body (on the pedestal)
  std::string hand_body;               // body whose orientation is eef_quat
  std::vector<std::string> joints;     // [n] arm joints, base to wrist
  std::vector<std::string> actuators;  // [n] torque motors, same order
  std::vector<double> rest_pose;       // [n] rad
  std::vector<double> position_min;    // [n] rad, the joint ranges of the MJCF (test_models)
  std::vector<double> position_max;    // [n] rad
  std::vector<double> velocity_limit;  // [n] rad/s, the hardware's joint speed limits (datasheet)
  // [n] the joint names the vendor's ROS 2 driver uses (same order as `joints`), e.g. UR's
  // shoulder_pan_joint; ros2_control topics carry these (docs/real_arm.md).
  std::vector<std::string> ros2_joints;
  // Height (m) of the arm's base origin above the floor (robosuite's RethinkMount: 0.912).
  double mount_height_m = 0.0;
  GripperSpec gripper;  // used by Door; Wipe mounts the wiping tool instead
};

// Task version 2's gripper of the robot (models/v2/): the same joints in the same order, so
// observations keep their size; the Robotiq's six joints follow one servo through joint
// equalities. It starts half open, as version 2 reset it. For the version-2 ablation only.
GripperSpec version2_gripper(const std::string& robot_name);

// "panda" or "ur5e"; throws qavatar_msgs::ConfigError naming the unknown robot and the known ones.
const RobotSpec& robot_spec(const std::string& name);
std::vector<std::string> robot_names();

}  // namespace qavatar_sim
