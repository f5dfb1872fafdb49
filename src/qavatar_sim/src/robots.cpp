#include "qavatar_sim/robots.hpp"

#include <cmath>

#include "qavatar_msgs/errors.hpp"

namespace qavatar_sim {
namespace {

// Base origin height of both arms: robosuite's mount puts the arm's root body at z 0.912
// (bottom_offset -0.922 + 0.01; robosuite_v131.md section 4).
constexpr double kMountHeight_m = 0.912;

RobotSpec make_panda() {
  RobotSpec r;
  r.name = "panda";
  r.arm_file = "panda.xml";
  r.base_body = "panda_link0";
  r.hand_body = "panda_hand";
  for (int i = 1; i <= 7; ++i) {
    r.joints.push_back("panda_joint" + std::to_string(i));
    r.actuators.push_back("panda_joint" + std::to_string(i) + "_motor");
  }
  r.rest_pose = {0.0, M_PI / 16.0, 0.0, -5.0 * M_PI / 6.0, 0.0, M_PI - 0.2, M_PI / 4.0};
  r.position_min = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
  r.position_max = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
  r.velocity_limit = {2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100};  // Franka datasheet
  r.ros2_joints = r.joints;  // franka_ros2 names the Panda's joints as we do
  r.mount_height_m = kMountHeight_m;
  r.gripper.bodies_file = "panda_gripper.xml";
  r.gripper.extras_file = "panda_gripper_actuators.xml";
  r.gripper.joints = {"panda_finger_joint1", "panda_finger_joint2"};
  r.gripper.actuators = {"panda_finger1_servo", "panda_finger2_servo"};
  // robosuite's signs: finger 1 opens toward +0.04, finger 2 toward -0.04 (both axes +y).
  r.gripper.open_ctrl = {0.04, -0.04};
  r.gripper.closed_ctrl = {0.0, 0.0};
  r.gripper.open_qpos = {0.04, -0.04};
  r.gripper.closed_qpos = {0.0, 0.0};
  r.gripper.initial_qpos = {0.020833, -0.020833};  // panda_gripper.py init_qpos
  return r;
}

RobotSpec make_ur5e() {
  RobotSpec r;
  r.name = "ur5e";
  r.arm_file = "ur5e.xml";
  r.base_body = "ur5e_base";
  r.hand_body = "ur5e_flange";
  r.joints = {"ur5e_shoulder_pan", "ur5e_shoulder_lift", "ur5e_elbow",
              "ur5e_wrist_1",      "ur5e_wrist_2",       "ur5e_wrist_3"};
  for (const auto& j : r.joints) r.actuators.push_back(j + "_motor");
  r.rest_pose = {-0.470, -1.735, 2.480, -2.275, -1.590, -1.991};
  // robosuite's ur5e/robot.xml ranges, as written there (+-6.28319, elbow +-3.14159).
  r.position_min = {-6.28319, -6.28319, -3.14159, -6.28319, -6.28319, -6.28319};
  r.position_max = {6.28319, 6.28319, 3.14159, 6.28319, 6.28319, 6.28319};
  r.velocity_limit.assign(6, M_PI);  // 180 deg/s on every joint
  r.ros2_joints = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
                   "wrist_2_joint",      "wrist_3_joint"};  // ur_robot_driver
  r.mount_height_m = kMountHeight_m;
  r.gripper.bodies_file = "robotiq85.xml";
  r.gripper.extras_file = "robotiq85_actuators.xml";
  // robosuite's order (gripper_qpos / gripper_qvel): finger_joint, left inner finger, left
  // inner knuckle, right outer knuckle, right inner finger, right inner knuckle.
  r.gripper.joints = {"robotiq_finger_joint",       "robotiq_left_inner_finger",
                      "robotiq_left_inner_knuckle", "robotiq_right_outer_knuckle",
                      "robotiq_right_inner_finger", "robotiq_right_inner_knuckle"};
  r.gripper.actuators = {"robotiq_finger_1", "robotiq_finger_2"};  // both get the same c
  r.gripper.open_ctrl = {0.0, 0.0};
  r.gripper.closed_ctrl = {0.8, 0.8};
  // The parallel-finger pose (inner fingers -theta) the linkage takes at each end.
  r.gripper.open_qpos = {0, 0, 0, 0, 0, 0};
  r.gripper.closed_qpos = {0.8, -0.8, 0.8, 0.8, -0.8, 0.8};
  // robotiq_85_gripper.py init_qpos: the knuckles start just outside their lower limit of 0.
  r.gripper.initial_qpos = {-0.026, -0.267, -0.200, -0.026, -0.267, -0.200};
  return r;
}

}  // namespace

GripperSpec version2_gripper(const std::string& robot_name) {
  GripperSpec g = robot_spec(robot_name).gripper;
  g.bodies_file = "v2/" + g.bodies_file;
  g.extras_file = "v2/" + g.extras_file;
  if (robot_name == "ur5e") {
    g.joints = {"robotiq_left_outer_knuckle", "robotiq_left_inner_finger",
                "robotiq_left_inner_knuckle", "robotiq_right_outer_knuckle",
                "robotiq_right_inner_finger", "robotiq_right_inner_knuckle"};
    g.actuators = {"robotiq_servo"};
    g.open_ctrl = {0.0};
    g.closed_ctrl = {0.8};
    g.closed_qpos = {0.8, -0.8, 0.8, 0.8, -0.8, 0.8};  // the equalities' signs, in this order
  }
  g.initial_qpos.resize(g.joints.size());
  for (size_t i = 0; i < g.joints.size(); ++i)
    g.initial_qpos[i] = 0.5 * (g.open_qpos[i] + g.closed_qpos[i]);
  return g;
}

std::vector<std::string> robot_names() { return {"panda", "ur5e"}; }

const RobotSpec& robot_spec(const std::string& name) {
  static const RobotSpec kPanda = make_panda();
  static const RobotSpec kUr5e = make_ur5e();
  if (name == "panda") return kPanda;
  if (name == "ur5e") return kUr5e;
  throw qavatar_msgs::ConfigError("unknown robot '" + name + "' (known: panda, ur5e)");
}

}  // namespace qavatar_sim
