#include "sim_node_config.hpp"

#include <sstream>

#include "qavatar_msgs/config_table.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/learner_protocol.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/topics.hpp"
#include "qavatar_sim/registry.hpp"
#include "transition_sender.hpp"

namespace qm = qavatar_msgs;
namespace dc = qavatar_sim::driver_contract;

namespace qavatar_sim {

namespace {

// sim_node's own parameters (the task's are the task table's, at the top level): one table for
// declare and read; what depends on several of them is checked in sim_node_config().
const qm::ConfigTable<SimNodeConfig>& sim_node_table() {
  using C = SimNodeConfig;
  static const auto table =
      qm::ConfigTable<C>("sim_node config")
          .range("env_id", &C::env_id, 0, 1e6, "environment id carried by every message")
          .choice("task", &C::task, task_names, "task")
          .choice("robot", &C::robot, robot_names, "robot arm")
          .names("mode", &C::lockstep, {{"lockstep", true}, {"realtime", false}},
                 "lockstep: wait for each step's action; realtime: step at the control rate")
          .text("namespace", &C::ns,
                "topic namespace (/<namespace>/observation ...); empty: the robot name. The "
                "ros2_control topics carry it only when it is set explicitly",
                false)
          .names(
              "interface", &C::interface,
              {{"qavatar", dc::Interface::kQavatar}, {"ros2_control", dc::Interface::kRos2Control}},
              "arm face: qavatar (Action on /<ns>/action) or ros2_control (realtime only: "
              "JointState on /joint_states beside robot_state, Float64MultiArray in rad/s "
              "on /forward_velocity_controller/commands instead of Action)")
          .range("episodes", &C::episodes, 0, 1e9,
                 "stop after this many episodes (0: run until stopped)")
          .range("seed", &C::seed, 0, 1e15, "episode k is reset with seed + k")
          .range("observation_resend_s", &C::observation_resend_s, 0.01, 60.0,
                 "lockstep: re-send the pending observation after this (also while waiting "
                 "for the learner's credit)")
          .range("wait_for_subscribers", &C::wait_for_subscribers, 0, 1000,
                 "wait for this many transition subscribers before the first step")
          .text("qos_profiles_file", &C::qos_profiles_file, "Fast DDS XML profiles file", false)
          .range("transition_queue_mib", &C::transition_queue_mib, 0.01, 65536.0,
                 "memory bound of the transitions not yet acknowledged by the readers (MiB); "
                 "when full, the task pauses until they drain")
          .flag("exclusive", &C::exclusive,
                "refuse to start when another node already publishes under this namespace, "
                "and stop (exit 1) when one is found later")
          .flag("learner_protocol", &C::learner_protocol,
                "with a learner_node (docs/node_graph.md): transitions are released only once "
                "the learner's checkpoint holds them, re-sent to a restarted learner, and in "
                "lockstep each step waits for the learner's credit")
          .text("run", &C::run,
                "learner protocol: the run this sim feeds (the learner's out); only that "
                "learner admits it and only its feedback is obeyed",
                false)
          .range("learner_timeout_s", &C::learner_timeout_s, 0.1, 3600.0,
                 "learner protocol: after this long without feedback from the bound learner "
                 "another learner of the run may bind this sim (a restart)")
          .range("credit_window", &C::credit_window, 1, 1e9,
                 "learner protocol: transitions a lockstep sim may produce before any credit")
          .choice(
              "role", &C::role,
              [] {
                return std::vector<std::string>{"train", "evaluation"};
              },
              "train: publish transitions; evaluation: run the learner's evaluation requests "
              "(no transitions)");
  return table;
}

}  // namespace

void declare_sim_node_parameters(qm::Parameters& p) {
  sim_node_table().declare(p, "");
  declare_task_parameters(p, "");  // horizon, horizon_is_terminal, ..., models_dir
}

SimNodeConfig sim_node_config(const qm::Parameters& p) {
  SimNodeConfig c = sim_node_table().read(p, "");
  c.task_config = task_config_from_parameters(p, "");
  // The UR driver's topics have no namespace (/joint_states) unless one is asked for.
  c.ros2_ns = p.source("namespace") == "default" ? "" : c.ns;
  if (c.ns.empty()) c.ns = c.robot;
  // ros2_control commands carry no (episode, step) ids, so nothing could say which lockstep
  // step one answers: they only make sense for an arm that steps at the control rate.
  if (c.interface == dc::Interface::kRos2Control && c.lockstep)
    throw qm::ConfigError(
        "interface 'ros2_control' needs mode 'realtime' (its commands carry "
        "no step ids to answer a lockstep step with)");
  // An evaluation sim runs the learner's requested episodes one step per action.
  if (c.evaluation_role() && !c.lockstep)
    throw qm::ConfigError("role 'evaluation' needs mode 'lockstep'");
  for (const qm::topics::Spec& t : qm::topics::table())  // ConfigError for a namespace ROS 2
    if (t.per_arm) qm::dds_topic_name(qm::topics::name(t.topic, c.ns));  // would reject
  if (c.interface == dc::Interface::kRos2Control) {
    const dc::Topics ros2 = dc::topics(dc::Interface::kRos2Control, c.ros2_ns);
    qm::dds_topic_name(ros2.state);
    qm::dds_topic_name(ros2.command);
  }
  return c;
}

std::string start_summary(const SimNodeConfig& c, const qavatar_core::EnvSpec& s, size_t arm_joints,
                          int domain_id, size_t queue_bytes, size_t transition_bytes) {
  namespace dc = driver_contract;
  const dc::Topics ros2 = dc::topics(dc::Interface::kRos2Control, c.ros2_ns);
  std::ostringstream out;
  out << "env " << c.env_id << ": " << s.task << "/" << s.robot << " obs "
      << s.observation_space.dim() << " act " << s.action_space.dim() << ", "
      << (c.lockstep ? "lockstep" : "realtime") << ", "
      << arm_controller_name(c.task_config.arm_controller) << " arm controller"
      << ", topics under " << c.prefix();
  if (c.interface == dc::Interface::kRos2Control)
    out << ", ros2_control: state on " << ros2.state << ", commands (rad/s, " << arm_joints
        << " values) on " << ros2.command;
  out << ", domain " << domain_id << ", transition queue " << queue_bytes / 1024 << " KiB (about "
      << queue_bytes / (transition_bytes + TransitionOutbox::kEntryOverhead) << " transitions)";
  return out.str();
}

}  // namespace qavatar_sim
