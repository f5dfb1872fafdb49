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

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/node_main.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_sim/arm_face.hpp"
#include "qavatar_sim/driver_contract.hpp"
#include "qavatar_sim/robots.hpp"

namespace qm = qavatar_msgs;
namespace qs = qavatar_sim;
namespace dc = qavatar_sim::driver_contract;
using Clock = std::chrono::steady_clock;

namespace {

// The mock's hardware: q += v dt per period, stopped at the joint ranges; the gripper command's
// sign integrated, 0.25 per period, as the sim's gripper controller does.
class KinematicArm : public qs::ArmInterface {
 public:
  KinematicArm(const qs::RobotSpec& spec, bool gripper, double period_s)
      : spec_(spec),
        gripper_(gripper),
        period_s_(period_s),
        position_(spec.rest_pose),
        velocity_(spec.joints.size(), 0.0) {}

  qs::ReturnType on_configure() override { return qs::ReturnType::kOk; }
  qs::ReturnType on_activate() override { return qs::ReturnType::kOk; }
  qs::ReturnType on_deactivate() override { return qs::ReturnType::kOk; }
  const std::vector<std::string>& joint_names() const override { return spec_.joints; }
  const std::string& last_error() const override { return error_; }

  qs::ReturnType write(const qs::ArmCommand& c) override {
    bool stopped = false;
    for (size_t i = 0; i < position_.size(); ++i) {
      velocity_[i] = c.joint_velocity[i];
      const double q = position_[i] + velocity_[i] * period_s_;
      position_[i] = std::clamp(q, spec_.position_min[i], spec_.position_max[i]);
      if (position_[i] != q) {  // at its range the joint stops, as a real arm's would
        velocity_[i] = 0.0;
        stopped = true;
      }
    }
    if (gripper_) {
      const double g = c.gripper;
      gripper_command_ =
          std::clamp(gripper_command_ + kGripperStep * ((g > 0) - (g < 0)), -1.0, 1.0);
    }
    limit_stops_ += stopped ? 1 : 0;
    return qs::ReturnType::kOk;
  }

  void hold() override { std::fill(velocity_.begin(), velocity_.end(), 0.0); }

  qs::ReturnType read(qs::ArmState* s) override {
    s->position = position_;
    s->velocity = velocity_;
    s->effort.clear();  // kinematic: no efforts (reported as zeros)
    s->gripper_position.clear();
    if (gripper_) {  // -1 open .. +1 closed, linear between the spec's joint positions
      const double closed = 0.5 * (gripper_command_ + 1.0);
      for (size_t j = 0; j < spec_.gripper.joints.size(); ++j) {
        s->gripper_position.push_back(
            spec_.gripper.open_qpos[j] +
            closed * (spec_.gripper.closed_qpos[j] - spec_.gripper.open_qpos[j]));
      }
    }
    s->gripper_velocity.clear();  // the mock's gripper moves between periods only
    // No kinematics here: the end-effector pose is not computed (zeros, identity orientation).
    s->eef_position = {0.0, 0.0, 0.0};
    s->eef_orientation = {1.0, 0.0, 0.0, 0.0};
    return qs::ReturnType::kOk;
  }

  uint64_t limit_stops() const { return limit_stops_; }

 private:
  static constexpr double kGripperStep = 0.25;  // per control period (0.01 per physics step x 25)

  const qs::RobotSpec& spec_;
  const bool gripper_;
  const double period_s_;
  std::string error_;
  std::vector<double> position_;  // [n] rad
  std::vector<double> velocity_;  // [n] rad/s
  double gripper_command_ = 0.0;  // -1 open .. +1 closed; half open at start, as the sim's
  uint64_t limit_stops_ = 0;      // periods in which a joint was stopped at its range
};

struct Counters {
  uint64_t steps = 0;
  uint64_t watchdog_holds = 0;    // periods held because no valid command came in time
  uint64_t clamped_commands = 0;  // periods whose command had a value out of range (clamped)
  uint64_t overruns = 0;          // a period that took longer than the period
};

class MockArmNode {
 public:
  MockArmNode(qm::ShutdownSignal& shutdown, const qm::Parameters& p)
      : shutdown_(shutdown),
        spec_(qs::robot_spec(p.get<std::string>("robot"))),
        interface_(dc::interface_from_name(p.get<std::string>("interface"))),
        period_s_(1.0 / p.get<double>("rate_hz")),
        gripper_(interface_ == dc::Interface::kQavatar && p.get<bool>("gripper")),
        arm_(spec_, gripper_, period_s_) {
    std::string ns = p.get<std::string>("namespace");
    // qavatar: like sim_node, the robot's name by default; ros2_control: the UR driver's
    // unprefixed topics by default.
    if (ns.empty() && interface_ == dc::Interface::kQavatar) ns = spec_.name;
    const dc::Topics topics = dc::topics(interface_, ns);
    qm::dds_topic_name(topics.state);  // ConfigError for a namespace ROS 2 would reject
    node_ = std::make_unique<qm::Node>("mock_arm_node");
    qs::ArmFaceOptions o;
    o.commands = interface_;
    o.ns = ns;
    o.ros2_ns = ns;
    o.robot_state = interface_ == dc::Interface::kQavatar;
    o.joint_state = interface_ == dc::Interface::kRos2Control;
    o.period_s = period_s_;
    o.command_size = spec_.joints.size() + (gripper_ ? 1 : 0);
    face_ = std::make_unique<qs::ArmFace>(*node_, spec_, gripper_, std::move(o));
    log().info(spec_.name, " mock arm, interface ", p.get<std::string>("interface"), ", state on ",
               topics.state, ", commands (", spec_.joints.size() + (gripper_ ? 1 : 0),
               " values) on ", topics.command, ", ", p.get<double>("rate_hz"), " Hz, domain ",
               node_->domain_id());
  }

  int run() {
    std::cout << "mock_arm_node ready" << std::endl;
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s_));
    auto next = Clock::now() + period;
    while (!shutdown_.requested()) {
      control_period();
      if (Clock::now() > next) {
        ++c_.overruns;
        next = Clock::now();
      }
      shutdown_.wait_for(next - Clock::now());
      next += period;
    }
    const qm::ReaderStats r = face_->command_stats();
    std::cout << "mock_arm_node stats steps=" << c_.steps << " watchdog_holds=" << c_.watchdog_holds
              << " rejected_commands=" << face_->rejected()
              << " clamped_commands=" << c_.clamped_commands
              << " limit_stops=" << arm_.limit_stops() << " commands_received=" << r.received
              << " decode_failures=" << r.decode_failures
              << " type_mismatches=" << r.type_mismatches
              << " incompatible_qos_requested=" << r.incompatible_qos << " overruns=" << c_.overruns
              << std::endl;
    return qm::kExitSuccess;
  }

 private:
  const qm::Logger& log() const { return node_->logger(); }

  void control_period() {
    const qs::ArmFace::Period p = face_->control_period(arm_);
    ++c_.steps;
    if (!p.rejected.empty()) {
      log().warn_throttled(reject_throttle_, "rejected command (", p.rejected, "): holding (",
                           face_->rejected(), " rejected)");
    }
    if (!p.commanded) ++c_.watchdog_holds;  // every period without a command in force
    if (p.expired) {
      log().warn_throttled(watchdog_throttle_, "watchdog: no command for ", dc::kWatchdogPeriods,
                           " control periods, holding (", c_.watchdog_holds, " holds)");
    }
    c_.clamped_commands += p.clamped ? 1 : 0;
  }

  qm::ShutdownSignal& shutdown_;
  const qs::RobotSpec& spec_;
  const dc::Interface interface_;
  const double period_s_;  // s, 1 / rate_hz
  const bool gripper_;
  KinematicArm arm_;  // control loop only
  std::unique_ptr<qm::Node> node_;
  std::unique_ptr<qs::ArmFace> face_;
  Counters c_;
  qm::Throttle reject_throttle_{2.0}, watchdog_throttle_{2.0};
};

}  // namespace

int main(int argc, char** argv) {
  return qm::node_main(
      "mock_arm_node", argc, argv,
      [](qm::Parameters& p) {
        p.declare_choice("robot", "ur5e", qs::robot_names(), "robot arm (joint names and limits)");
        p.declare_choice("interface", "qavatar", dc::interface_names(),
                         "qavatar: RobotState + normalised Action; ros2_control: JointState + "
                         "Float64MultiArray in rad/s (the UR ROS 2 driver's topics)");
        p.declare("namespace", std::string(),
                  "topic namespace; empty: the robot name (qavatar) or none (ros2_control)");
        p.declare_range("rate_hz", 20.0, 1.0, 1000.0, "control rate: state out, watchdog period");
        p.declare("gripper", true,
                  "qavatar: the action carries a gripper command after the joints (Door's layout)");
      },
      [&](qm::ShutdownSignal& shutdown, const qm::Parameters& p) {
        MockArmNode node(shutdown, p);
        return node.run();
      });
}
