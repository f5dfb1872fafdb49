#include "sim_node_config.hpp"

#include <sstream>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/learner_protocol.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/topics.hpp"
#include "qavatar_sim/registry.hpp"
#include "transition_sender.hpp"

namespace qm = qavatar_msgs;
namespace dc = qavatar_sim::driver_contract;

namespace qavatar_sim {

void declare_sim_node_parameters(qm::Parameters& p) {
  p.declare_range("env_id", int64_t{0}, 0, 1e6, "environment id carried by every message");
  p.declare_choice("task", "door", task_names(), "task");
  p.declare_choice("robot", "ur5e", robot_names(), "robot arm");
  p.declare_choice("mode", "lockstep", {"lockstep", "realtime"},
                   "lockstep: wait for each step's action; realtime: step at the control rate");
  p.declare("namespace", std::string(),
            "topic namespace (/<namespace>/observation ...); empty: the robot name. The "
            "ros2_control topics carry it only when it is set explicitly");
  p.declare_choice("interface", "qavatar", dc::interface_names(),
                   "arm face: qavatar (Action on /<ns>/action) or ros2_control (realtime only: "
                   "JointState on /joint_states beside robot_state, Float64MultiArray in rad/s "
                   "on /forward_velocity_controller/commands instead of Action)");
  p.declare_range("episodes", int64_t{0}, 0, 1e9,
                  "stop after this many episodes (0: run until stopped)");
  p.declare_range("seed", int64_t{0}, 0, 1e15, "episode k is reset with seed + k");
  declare_task_parameters(p, "");  // horizon, horizon_is_terminal, ..., models_dir
  p.declare_range("observation_resend_s", 1.0, 0.01, 60.0,
                  "lockstep: re-send the pending observation after this");
  p.declare_range("wait_for_subscribers", int64_t{0}, 0, 1000,
                  "wait for this many transition subscribers before the first step");
  p.declare("qos_profiles_file", std::string(), "Fast DDS XML profiles file");
  p.declare_range("transition_queue_mib", 64.0, 0.01, 65536.0,
                  "memory bound of the transitions not yet acknowledged by the readers (MiB); "
                  "when full, the task pauses until they drain");
  p.declare("exclusive", false,
            "refuse to start when another node already publishes under this namespace");
  p.declare("learner_protocol", false,
            "with a learner_node (docs/node_graph.md): transitions are released only once the "
            "learner's checkpoint holds them, re-sent to a restarted learner, and in lockstep "
            "each step waits for the learner's credit");
  p.declare("run", std::string(),
            "learner protocol: the run this sim feeds (the learner's out); only that "
            "learner admits it and only its feedback is obeyed");
  p.declare_range("learner_timeout_s", qm::learner_protocol::kDefaultLearnerTimeoutS, 0.1, 3600.0,
                  "learner protocol: after this long without feedback from the bound learner "
                  "another learner of the run may bind this sim (a restart)");
  p.declare_range("credit_window", qm::learner_protocol::kDefaultCreditWindow, 1, 1e9,
                  "learner protocol: transitions a lockstep sim may produce before any credit");
  p.declare_choice("role", "train", {"train", "evaluation"},
                   "train: publish transitions; evaluation: run the learner's evaluation "
                   "requests (no transitions)");
}

SimNodeConfig sim_node_config(const qm::Parameters& p) {
  SimNodeConfig c;
  c.env_id = static_cast<uint32_t>(p.get<int64_t>("env_id"));
  c.task = p.get<std::string>("task");
  c.robot = p.get<std::string>("robot");
  c.task_config = task_config_from_parameters(p, "");
  c.lockstep = p.get<std::string>("mode") == "lockstep";
  c.interface = dc::interface_from_name(p.get<std::string>("interface"));
  c.ns = p.get<std::string>("namespace");
  // The UR driver's topics have no namespace (/joint_states) unless one is asked for.
  c.ros2_ns = p.source("namespace") == "default" ? "" : c.ns;
  if (c.ns.empty()) c.ns = c.robot;
  c.episodes = p.get<int64_t>("episodes");
  c.seed = static_cast<uint64_t>(p.get<int64_t>("seed"));
  c.observation_resend_s = p.get<double>("observation_resend_s");
  c.wait_for_subscribers = static_cast<size_t>(p.get<int64_t>("wait_for_subscribers"));
  c.qos_profiles_file = p.get<std::string>("qos_profiles_file");
  c.transition_queue_bytes =
      static_cast<size_t>(p.get<double>("transition_queue_mib") * 1024 * 1024);
  c.exclusive = p.get<bool>("exclusive");
  c.learner_protocol = p.get<bool>("learner_protocol");
  c.run = p.get<std::string>("run");
  c.learner_timeout_s = p.get<double>("learner_timeout_s");
  c.credit_window = static_cast<uint64_t>(p.get<int64_t>("credit_window"));
  c.role = p.get<std::string>("role");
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
