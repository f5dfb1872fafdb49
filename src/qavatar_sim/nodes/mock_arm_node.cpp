// mock_arm_node: the smallest driver that meets the real-arm contract (docs/real_arm.md), without
// MuJoCo: like ros2_control's mock hardware, the joint state is the kinematic integral of the
// commanded joint velocities, q += v dt at the control rate, stopped at the joint ranges.
//
// interface:=qavatar       RobotState on /<ns>/robot_state (sensor_data), normalised Action
//                          (reliable) in on /<ns>/action: v = 0.5 rad/s * clamp(a, -1, 1), and
//                          with gripper:=true one more value, the gripper command (its sign is
//                          integrated, 0.25 per period, as the sim's gripper controller does).
// interface:=ros2_control  sensor_msgs/JointState on [/<ns>]/joint_states (reliable, keep last
//                          10: every reader matches it), and std_msgs/Float64MultiArray in
//                          rad/s (best effort: every writer matches it) on
//                          [/<ns>]/forward_velocity_controller/commands, clamped to the joint
//                          speed limits; the vendor driver's joint names; no gripper.
// Both: no valid command for 2 control periods -> zero-velocity hold; a command with the wrong
// size or a NaN/Inf -> rejected (counted, logged throttled) and the arm holds at once.
// Action ids (env_id, episode, step) are not checked: a driver has no episodes.
// Prints "mock_arm_node ready" and, at exit (SIGINT/SIGTERM, exit 0), one
// "mock_arm_node stats ..." line; exits 2 on bad parameters.
#include <algorithm>
#include <iostream>
#include <mutex>
#include <optional>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_sim/driver_contract.hpp"
#include "qavatar_sim/robots.hpp"

namespace qm = qavatar_msgs;
namespace qs = qavatar_sim;
namespace dc = qavatar_sim::driver_contract;
using Clock = std::chrono::steady_clock;

namespace {

struct Counters {
  uint64_t steps = 0;
  uint64_t watchdog_holds = 0;     // periods held because no valid command came in time
  uint64_t rejected_commands = 0;  // wrong size or non-finite
  uint64_t clamped_commands = 0;   // commands with a value out of range (clamped)
  uint64_t limit_stops = 0;        // periods in which a joint was stopped at its range
  uint64_t overruns = 0;           // a period that took longer than the period
};

class MockArmNode {
 public:
  MockArmNode(qm::ShutdownSignal& shutdown, const qm::Parameters& p)
      : shutdown_(shutdown),
        spec_(qs::robot_spec(p.get<std::string>("robot"))),
        interface_(dc::interface_from_name(p.get<std::string>("interface"))),
        period_s_(1.0 / p.get<double>("rate_hz")),
        gripper_(interface_ == dc::Interface::kQavatar && p.get<bool>("gripper")),
        position_(spec_.rest_pose),
        velocity_(spec_.joints.size(), 0.0) {
    std::string ns = p.get<std::string>("namespace");
    // qavatar: like sim_node, the robot's name by default; ros2_control: the UR driver's
    // unprefixed topics by default.
    if (ns.empty() && interface_ == dc::Interface::kQavatar) ns = spec_.name;
    const dc::Topics topics = dc::topics(interface_, ns);
    qm::dds_topic_name(topics.state);  // ConfigError for a namespace ROS 2 would reject
    node_ = std::make_unique<qm::Node>("mock_arm_node");
    if (interface_ == dc::Interface::kQavatar) {
      state_pub_ =
          node_->create_publisher<qm::msg::RobotState>(topics.state, qm::Qos::sensor_data());
      action_sub_ = node_->create_subscription<qm::msg::Action>(
          topics.command, qm::Qos::reliable(), [this](const qm::msg::Action& a) {
            on_command(std::vector<double>(a.values().begin(), a.values().end()));
          });
      joint_names_ = spec_.joints;
      if (gripper_) {
        for (const auto& j : spec_.gripper.joints) joint_names_.push_back(j);
      }
    } else {
      joint_state_pub_ =
          node_->create_publisher<sensor_msgs::msg::JointState>(topics.state, qm::Qos::reliable());
      command_sub_ = node_->create_subscription<std_msgs::msg::Float64MultiArray>(
          topics.command, qm::Qos::sensor_data(),
          [this](const std_msgs::msg::Float64MultiArray& m) { on_command(m.data()); });
      joint_names_ = spec_.ros2_joints;
    }
    log().info(spec_.name, " mock arm, interface ", p.get<std::string>("interface"), ", state on ",
               topics.state, ", commands (", command_size(), " values) on ", topics.command, ", ",
               p.get<double>("rate_hz"), " Hz, domain ", node_->domain_id());
  }

  int run() {
    std::cout << "mock_arm_node ready" << std::endl;
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s_));
    auto next = Clock::now() + period;
    while (!shutdown_.requested()) {
      step(period);
      publish_state();
      if (Clock::now() > next) {
        ++c_.overruns;
        next = Clock::now();
      }
      shutdown_.wait_for(next - Clock::now());
      next += period;
    }
    const qm::ReaderStats r = action_sub_ ? action_sub_->stats() : command_sub_->stats();
    std::lock_guard<std::mutex> lock(mutex_);
    std::cout << "mock_arm_node stats steps=" << c_.steps << " watchdog_holds=" << c_.watchdog_holds
              << " rejected_commands=" << c_.rejected_commands
              << " clamped_commands=" << c_.clamped_commands << " limit_stops=" << c_.limit_stops
              << " commands_received=" << r.received << " decode_failures=" << r.decode_failures
              << " type_mismatches=" << r.type_mismatches
              << " incompatible_qos_requested=" << r.incompatible_qos << " overruns=" << c_.overruns
              << std::endl;
    return qm::kExitSuccess;
  }

 private:
  const qm::Logger& log() const { return node_->logger(); }
  size_t command_size() const { return spec_.joints.size() + (gripper_ ? 1 : 0); }

  // DDS listener thread.
  void on_command(std::vector<double> values) {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string problem = dc::command_problem(values, command_size());
    if (!problem.empty()) {
      ++c_.rejected_commands;
      log().warn_throttled(reject_throttle_, "rejected command (", problem, "): holding (",
                           c_.rejected_commands, " rejected)");
      command_.reset();  // hold at once, as sim_node does for a rejected action
      return;
    }
    command_ = std::move(values);
    received_at_ = Clock::now();
  }

  // One control period: the command in force (or the hold) becomes the joint velocities.
  void step(Clock::duration period) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++c_.steps;
    const size_t n = spec_.joints.size();
    const bool fresh = command_ && Clock::now() - received_at_ <= dc::kWatchdogPeriods * period;
    if (!fresh) {  // counted like sim_node's: every period without a command in force
      ++c_.watchdog_holds;
      if (command_) {
        log().warn_throttled(watchdog_throttle_, "watchdog: no command for ", dc::kWatchdogPeriods,
                             " control periods, holding (", c_.watchdog_holds, " holds)");
      }
      command_.reset();
      std::fill(velocity_.begin(), velocity_.end(), 0.0);
      return;
    }
    bool clamped = false, stopped = false;
    for (size_t i = 0; i < n; ++i) {
      const double limit = interface_ == dc::Interface::kQavatar ? 1.0 : spec_.velocity_limit[i];
      const double v = std::clamp((*command_)[i], -limit, limit);
      clamped = clamped || v != (*command_)[i];
      velocity_[i] = interface_ == dc::Interface::kQavatar ? qs::kActionVelocityScale * v : v;
      const double q = position_[i] + velocity_[i] * period_s_;
      position_[i] = std::clamp(q, spec_.position_min[i], spec_.position_max[i]);
      if (position_[i] != q) {  // at its range the joint stops, as a real arm's would
        velocity_[i] = 0.0;
        stopped = true;
      }
    }
    if (gripper_) {
      const double g = (*command_)[n];
      clamped = clamped || std::abs(g) > 1.0;
      gripper_command_ =
          std::clamp(gripper_command_ + kGripperStep * ((g > 0) - (g < 0)), -1.0, 1.0);
    }
    c_.clamped_commands += clamped ? 1 : 0;
    c_.limit_stops += stopped ? 1 : 0;
  }

  void publish_state() {
    std::vector<double> pos, vel;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pos = position_;
      vel = velocity_;
    }
    if (joint_state_pub_) {
      sensor_msgs::msg::JointState m;
      const qm::msg::Time t = qm::now_stamp();
      m.header().stamp().sec(t.sec());
      m.header().stamp().nanosec(t.nanosec());
      m.name(joint_names_);
      m.position(pos);
      m.velocity(vel);
      m.effort(std::vector<double>(pos.size(), 0.0));  // kinematic: no efforts
      joint_state_pub_->publish(m);
      return;
    }
    qm::msg::RobotState m;
    m.stamp(qm::now_stamp());
    m.robot(spec_.name);
    m.joint_names(joint_names_);
    std::vector<double> gripper;
    if (gripper_) {  // -1 open .. +1 closed, linear between the spec's joint positions
      const double closed = 0.5 * (gripper_command_ + 1.0);
      for (size_t j = 0; j < spec_.gripper.joints.size(); ++j) {
        gripper.push_back(spec_.gripper.open_qpos[j] +
                          closed * (spec_.gripper.closed_qpos[j] - spec_.gripper.open_qpos[j]));
      }
    }
    pos.insert(pos.end(), gripper.begin(), gripper.end());
    vel.resize(pos.size(), 0.0);  // the mock's gripper moves between periods only
    m.position(pos);
    m.velocity(vel);
    m.effort(std::vector<double>(pos.size(), 0.0));
    // No kinematics here: the end-effector pose is not computed (zeros, identity orientation).
    m.eef_position({0.0, 0.0, 0.0});
    m.eef_orientation({1.0, 0.0, 0.0, 0.0});
    m.gripper(gripper);
    state_pub_->publish(m);
  }

  static constexpr double kGripperStep = 0.25;  // per control period (0.01 per physics step x 25)

  qm::ShutdownSignal& shutdown_;
  const qs::RobotSpec& spec_;
  const dc::Interface interface_;
  const double period_s_;  // s, 1 / rate_hz
  const bool gripper_;
  std::unique_ptr<qm::Node> node_;
  std::unique_ptr<qm::Publisher<qm::msg::RobotState>> state_pub_;
  std::unique_ptr<qm::Subscription<qm::msg::Action>> action_sub_;
  std::unique_ptr<qm::Publisher<sensor_msgs::msg::JointState>> joint_state_pub_;
  std::unique_ptr<qm::Subscription<std_msgs::msg::Float64MultiArray>> command_sub_;
  std::vector<std::string> joint_names_;

  // guards command_, received_at_, position_, velocity_, gripper_command_, c_
  std::mutex mutex_;
  std::optional<std::vector<double>> command_;  // the command in force (interface units)
  Clock::time_point received_at_{};
  std::vector<double> position_;  // [n] rad
  std::vector<double> velocity_;  // [n] rad/s
  double gripper_command_ = 0.0;  // -1 open .. +1 closed; half open at start, as the sim's
  Counters c_;
  qm::Throttle reject_throttle_{2.0}, watchdog_throttle_{2.0};
};

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("mock_arm_node", [&] {
    qm::ShutdownSignal shutdown;  // first, before any DDS thread starts
    qm::Parameters p("mock_arm_node");
    p.declare_choice("robot", "ur5e", qs::robot_names(), "robot arm (joint names and limits)");
    p.declare_choice("interface", "qavatar", dc::interface_names(),
                     "qavatar: RobotState + normalised Action; ros2_control: JointState + "
                     "Float64MultiArray in rad/s (the UR ROS 2 driver's topics)");
    p.declare("namespace", std::string(),
              "topic namespace; empty: the robot name (qavatar) or none (ros2_control)");
    p.declare_range("rate_hz", 20.0, 1.0, 1000.0, "control rate: state out, watchdog period");
    p.declare("gripper", true,
              "qavatar: the action carries a gripper command after the joints (Door's layout)");
    if (p.parse_command_line(argc, argv)) {
      std::cout << p.help();
      return 0;
    }
    MockArmNode node(shutdown, p);
    return node.run();
  });
}
