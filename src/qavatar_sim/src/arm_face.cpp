#include "qavatar_sim/arm_face.hpp"

#include <algorithm>
#include <cmath>

namespace qm = qavatar_msgs;
namespace dc = qavatar_sim::driver_contract;

namespace qavatar_sim {

CommandGate::CommandGate(size_t command_size, std::chrono::duration<double> period)
    : size_(command_size),
      watchdog_(std::chrono::duration_cast<Clock::duration>(dc::kWatchdogPeriods * period)) {}

bool CommandGate::offer(Command c, Clock::time_point now) {
  const std::string problem = dc::command_problem(c.values, size_);
  std::lock_guard<std::mutex> lock(mutex_);
  fresh_ = true;
  if (!problem.empty()) {
    ++rejected_;
    rejected_reason_ = problem;
    command_.reset();  // hold at once
    return false;
  }
  rejected_reason_.clear();
  command_ = std::move(c);
  received_at_ = now;
  return true;
}

CommandGate::Decision CommandGate::in_force(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  Decision d;
  d.rejected.swap(rejected_reason_);
  // Like a drive, the last command stays in force until the watchdog expires.
  if (command_ && now - received_at_ <= watchdog_) {
    d.command = command_;
  } else if (command_) {
    d.expired = true;
    command_.reset();
  }
  fresh_ = false;
  return d;
}

std::optional<CommandGate::Decision> CommandGate::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!fresh_) return std::nullopt;
  Decision d;
  d.rejected.swap(rejected_reason_);
  d.command = std::move(command_);
  command_.reset();
  fresh_ = false;
  return d;
}

bool CommandGate::has_pending() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fresh_;
}

void CommandGate::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  command_.reset();
  rejected_reason_.clear();
  fresh_ = false;
}

uint64_t CommandGate::rejected() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rejected_;
}

ArmFace::ArmFace(qm::Node& node, const RobotSpec& robot, bool with_gripper, ArmFaceOptions o)
    : robot_(robot),
      with_gripper_(with_gripper),
      o_(std::move(o)),
      topics_(o_.commands == dc::Interface::kQavatar ? dc::topics(o_.commands, o_.ns)
                                                     : dc::topics(o_.commands, o_.ros2_ns)),
      joint_names_(robot.joints),
      gate_(o_.command_size, std::chrono::duration<double>(o_.period_s)) {
  if (with_gripper)
    joint_names_.insert(joint_names_.end(), robot.gripper.joints.begin(),
                        robot.gripper.joints.end());
  const dc::Topics ros2 = dc::topics(dc::Interface::kRos2Control, o_.ros2_ns);
  if (o_.robot_state)
    robot_state_ = node.create_publisher<qm::msg::RobotState>(
        dc::topics(dc::Interface::kQavatar, o_.ns).state, qm::Qos::sensor_data());
  // ros2_control's side: write reliable, read best effort, so that a ROS 2 peer's
  // SystemDefaultsQoS matches on either side (docs/real_arm.md).
  if (o_.joint_state)
    joint_state_ =
        node.create_publisher<sensor_msgs::msg::JointState>(ros2.state, qm::Qos::reliable());
  auto arrived = [this](CommandGate::Command c) {
    gate_.offer(std::move(c), CommandGate::Clock::now());
    if (o_.on_command) o_.on_command();
  };
  if (o_.commands == dc::Interface::kQavatar) {
    actions_ = node.create_subscription<qm::msg::Action>(
        topics_.command, qm::Qos::reliable(), [this, arrived](const qm::msg::Action& a) {
          if (o_.accept && !o_.accept(a)) return;
          arrived({std::vector<double>(a.values().begin(), a.values().end()), a.policy_version(),
                   a.episode(), a.step()});
        });
  } else {
    velocities_ = node.create_subscription<std_msgs::msg::Float64MultiArray>(
        topics_.command, qm::Qos::sensor_data(),
        [arrived](const std_msgs::msg::Float64MultiArray& m) {
          arrived({m.data(), 0, 0, 0});
        });
  }
}

void ArmFace::publish_state(const ArmState& s) {
  const qm::msg::Time stamp = qm::now_stamp();
  if (robot_state_) {
    qm::msg::RobotState m;
    m.stamp(stamp);
    m.robot(robot_.name);
    m.joint_names(joint_names_);
    std::vector<double> pos = s.position, vel = s.velocity, eff = s.effort;
    pos.insert(pos.end(), s.gripper_position.begin(), s.gripper_position.end());
    vel.insert(vel.end(), s.gripper_velocity.begin(), s.gripper_velocity.end());
    vel.resize(pos.size(), 0.0);
    eff.resize(pos.size(), 0.0);  // gripper efforts are not reported
    m.position(pos);
    m.velocity(vel);
    m.effort(eff);
    m.eef_position({s.eef_position[0], s.eef_position[1], s.eef_position[2]});
    m.eef_orientation(
        {s.eef_orientation[0], s.eef_orientation[1], s.eef_orientation[2], s.eef_orientation[3]});
    m.gripper(s.gripper_position);
    robot_state_->publish(m);
  }
  if (joint_state_) {  // what a joint_state_broadcaster publishes: the arm joints only
    sensor_msgs::msg::JointState j;
    j.header().stamp().sec(stamp.sec());
    j.header().stamp().nanosec(stamp.nanosec());
    j.name(robot_.ros2_joints);
    j.position(s.position);
    j.velocity(s.velocity);
    std::vector<double> effort = s.effort;
    effort.resize(s.position.size(), 0.0);
    j.effort(std::move(effort));
    joint_state_->publish(j);
  }
}

std::vector<double> action_from_rad_s(const std::vector<double>& rad_s, size_t action_dim) {
  std::vector<double> values(action_dim, 0.0);
  for (size_t i = 0; i < std::min(rad_s.size(), action_dim); ++i)
    values[i] = std::clamp(rad_s[i] / kActionVelocityScale, -1.0, 1.0);
  return values;
}

ArmCommand ArmFace::to_arm_command(const std::vector<double>& values, bool* clamped) const {
  const size_t n = robot_.joints.size();
  const bool normalised = o_.commands == dc::Interface::kQavatar;
  ArmCommand c;
  c.joint_velocity.resize(n);
  bool out_of_range = false;
  for (size_t i = 0; i < n && i < values.size(); ++i) {
    const double limit = normalised ? 1.0 : robot_.velocity_limit[i];
    const double v = std::clamp(values[i], -limit, limit);
    out_of_range = out_of_range || v != values[i];
    c.joint_velocity[i] = normalised ? kActionVelocityScale * v : v;
  }
  if (normalised && with_gripper_ && values.size() > n) {
    c.gripper = values[n];
    out_of_range = out_of_range || std::abs(c.gripper) > 1.0;
  }
  if (clamped) *clamped = out_of_range;
  return c;
}

ArmFace::Period ArmFace::control_period(ArmInterface& arm) {
  const CommandGate::Decision d = gate_.in_force(CommandGate::Clock::now());
  Period p;
  p.rejected = d.rejected;
  p.expired = d.expired;
  if (d.command) {
    arm.write(to_arm_command(d.command->values, &p.clamped));
    p.commanded = true;
  } else {
    arm.hold();
  }
  ArmState s;
  arm.read(&s);
  publish_state(s);
  return p;
}

std::vector<qm::WriterStats> ArmFace::writer_stats() const {
  std::vector<qm::WriterStats> w;
  if (robot_state_) w.push_back(robot_state_->stats());
  if (joint_state_) w.push_back(joint_state_->stats());
  return w;
}

qm::ReaderStats ArmFace::command_stats() const {
  return actions_ ? actions_->stats() : velocities_->stats();
}

}  // namespace qavatar_sim
