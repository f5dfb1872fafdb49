#pragma once

// The arm face on DDS (docs/real_arm.md), one implementation for sim_node (a MuJoCo arm),
// mock_arm_node (a kinematic one) and a real-arm driver: robot state out at the control rate,
// commands in, each validated as it arrives (wrong size, NaN/Inf: rejected, counted, the arm
// holds at once), and the watchdog: no valid command for kWatchdogPeriods control periods ->
// hold. Commands are given back as received, in the interface's units (a normalised Action on
// /<ns>/action, or rad/s on the UR driver's forward_velocity_controller/commands); the node
// clamps them to what its arm accepts. No MuJoCo.
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_sim/arm_interface.hpp"
#include "qavatar_sim/driver_contract.hpp"
#include "qavatar_sim/robots.hpp"

namespace qavatar_sim {

// The command in force, from the commands received: no DDS (ArmFace feeds it, tests drive it).
class CommandGate {
 public:
  using Clock = std::chrono::steady_clock;
  struct Command {
    std::vector<double> values;      // as received
    uint64_t policy_version = 0;     // of an Action (0 for a ros2_control command)
    uint32_t episode = 0, step = 0;  // an Action's ids (0 for a ros2_control command)
  };
  // What the arm does now: the command, or a hold (no command), with the reason when the hold
  // is a rejection (each rejection's reason is reported once).
  struct Decision {
    std::optional<Command> command;
    std::string rejected;
    bool expired = false;  // in_force: the watchdog just ended the command that was in force
  };

  CommandGate(size_t command_size, std::chrono::duration<double> period);
  // A command as it arrives; false (counted, the reason kept) when it is not a valid one.
  bool offer(Command c, Clock::time_point now);
  // Realtime: the newest valid command if it came within kWatchdogPeriods periods, else hold.
  Decision in_force(Clock::time_point now);
  // Lockstep: what arrived since the last take (a command or a rejection), or nothing.
  std::optional<Decision> take();
  bool has_pending() const;
  void clear();  // a new episode: nothing received so far answers it
  uint64_t rejected() const;

 private:
  const size_t size_;
  const Clock::duration watchdog_;
  mutable std::mutex mutex_;
  std::optional<Command> command_;
  Clock::time_point received_at_{};
  std::string rejected_reason_;  // of a rejection not reported yet
  bool fresh_ = false;           // something arrived since the last take()
  uint64_t rejected_ = 0;
};

// A ros2_control command (rad/s, the arm joints) as a normalised action of `action_dim` values
// (the arm joints, then a gripper command): clipped as the env would clip it, so that a huge
// finite rad/s cannot overflow a float to Inf; the gripper component stays 0 (its controller
// holds the gripper where it is).
std::vector<double> action_from_rad_s(const std::vector<double>& rad_s, size_t action_dim);

struct ArmFaceOptions {
  driver_contract::Interface commands = driver_contract::Interface::kQavatar;
  std::string ns;           // /<ns>/robot_state and /<ns>/action (no slashes)
  std::string ros2_ns;      // the ros2_control topics' namespace ("": /joint_states, as the driver)
  bool robot_state = true;  // publish RobotState on /<ns>/robot_state
  bool joint_state = false;  // publish JointState on the ros2_control state topic
  double period_s = 0.05;
  size_t command_size = 0;  // values per command
  // Listener thread, Actions only: whether this Action is for us (ids, versions); one that is
  // not is dropped without counting here (the node counts why).
  std::function<bool(const qavatar_msgs::msg::Action&)> accept;
  // Listener thread, after every command offered (to wake a loop waiting for one).
  std::function<void()> on_command;
};

class ArmFace {
 public:
  // The joint names of robot_state: the arm's, then the gripper's when `with_gripper`.
  ArmFace(qavatar_msgs::Node& node, const RobotSpec& robot, bool with_gripper, ArmFaceOptions o);

  void publish_state(const ArmState& s);
  // A command in the interface's units as the arm takes it, clamped: qavatar, joint velocity
  // kActionVelocityScale * clamp(a, -1, 1) and the gripper value after the joints; ros2_control,
  // rad/s clamped to the joints' speed limits. `clamped`: whether a value was out of range.
  ArmCommand to_arm_command(const std::vector<double>& values, bool* clamped = nullptr) const;

  // One control period of a driver: the command in force (or the hold) written to `arm`, then
  // its state published. What happened, for the driver's counters and log.
  struct Period {
    bool commanded = false;  // false: held (watchdog, rejection or no command yet)
    bool clamped = false;
    bool expired = false;
    std::string rejected;
  };
  Period control_period(ArmInterface& arm);
  CommandGate& gate() { return gate_; }
  const driver_contract::Topics& command_topics() const { return topics_; }
  driver_contract::Interface interface() const { return o_.commands; }

  std::vector<qavatar_msgs::WriterStats> writer_stats() const;
  qavatar_msgs::ReaderStats command_stats() const;
  uint64_t rejected() const { return gate_.rejected(); }

 private:
  const RobotSpec& robot_;
  const bool with_gripper_;
  ArmFaceOptions o_;
  driver_contract::Topics topics_;  // where commands come from (and the state of that interface)
  std::vector<std::string> joint_names_;
  CommandGate gate_;
  std::unique_ptr<qavatar_msgs::Publisher<qavatar_msgs::msg::RobotState>> robot_state_;
  std::unique_ptr<qavatar_msgs::Publisher<sensor_msgs::msg::JointState>> joint_state_;
  std::unique_ptr<qavatar_msgs::Subscription<qavatar_msgs::msg::Action>> actions_;
  std::unique_ptr<qavatar_msgs::Subscription<std_msgs::msg::Float64MultiArray>> velocities_;
};

}  // namespace qavatar_sim
