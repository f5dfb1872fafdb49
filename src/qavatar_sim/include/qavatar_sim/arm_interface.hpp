#pragma once

// The arm as a driver sees it, shaped like ros2_control's hardware::SystemInterface: a
// lifecycle (configure, activate, deactivate) and a read/write pair called once per control
// period. MujocoArm implements it on a MuJoCo model, mock_arm_node on a kinematic integrator,
// a real-arm driver on its hardware; ArmFace (arm_face.hpp) puts any of them on DDS. Hooks
// return a status and keep an "expected X, found Y" message instead of throwing. No MuJoCo,
// no DDS.
#include <array>
#include <string>
#include <vector>

namespace qavatar_sim {

enum class ReturnType { kOk, kError };

struct ArmState {
  std::vector<double> position;             // [n] rad
  std::vector<double> velocity;             // [n] rad/s
  std::vector<double> effort;               // [n] N m, last commanded torque
  std::vector<double> gripper_position;     // [g] rad or m (empty without a gripper)
  std::vector<double> gripper_velocity;     // [g]
  std::array<double, 3> eef_position{};     // world, m (grip site or wiping pad centre)
  std::array<double, 4> eef_orientation{};  // world quaternion (w, x, y, z) of the hand/flange
};

struct ArmCommand {
  std::vector<double> joint_velocity;  // [n] rad/s, clipped to +-max_joint_velocity
  double gripper = 0.0;                // sign: -1 opens, +1 closes, 0 holds (GripperController);
                                       // ignored without a gripper
};

class ArmInterface {
 public:
  virtual ~ArmInterface() = default;
  virtual ReturnType on_configure() = 0;   // resolve the hardware description
  virtual ReturnType on_activate() = 0;    // reset controllers (gripper half open); start in hold
  virtual ReturnType on_deactivate() = 0;  // hold and stop accepting commands
  virtual ReturnType read(ArmState* state) = 0;
  virtual ReturnType write(const ArmCommand& command) = 0;
  // Watchdog hold: zero joint velocity, gripper held where it is.
  virtual void hold() = 0;
  virtual const std::vector<std::string>& joint_names() const = 0;
  virtual const std::string& last_error() const = 0;
};

}  // namespace qavatar_sim
