#pragma once

// The wire contract of the node graph: every topic's ROS 2 name, message type and the QoS preset
// its writer uses (a profile `qavatar_<preset>` of config/dds/qavatar_qos.xml, which a user can
// override with FASTRTPS_DEFAULT_PROFILES_FILE), in one table that the nodes, driver-check and
// the tests read; docs/node_graph.md ("The wire contract") prints the same table and a test
// keeps the two equal. Also the numbers both ends of a topic must agree on. No DDS here
// (qos() is for the nodes, which link the runtime).
#include <stdexcept>
#include <string>
#include <vector>

#include "qavatar_msgs/qos.hpp"

namespace qavatar_msgs::topics {

enum class Topic {
  kRobotState,
  kObservation,
  kAction,
  kTransition,
  kEpisode,
  kEnvSpec,
  kPolicyWeights,
  kLearnerFeedback,
  kTrainingStatus,
};

struct Spec {
  Topic topic;
  const char* name;  // under /<ns> when per_arm, else the full ROS 2 name
  bool per_arm;      // one per arm namespace (/<ns>/...) or one for the graph
  const char* type;  // qavatar_msgs/msg/<type>
  const char* qos;   // the writer's preset (Qos::from_name)
  const char* flow;  // who writes -> who reads
};

inline const std::vector<Spec>& table() {
  static const std::vector<Spec> t = {
      {Topic::kRobotState, "robot_state", true, "RobotState", "sensor_data", "sim / driver -> any"},
      {Topic::kObservation, "observation", true, "Observation", "reliable", "sim -> policy"},
      {Topic::kAction, "action", true, "Action", "reliable", "policy -> sim / driver"},
      // Without the learner protocol the sim's transition writer keeps all (reliable_keep_all).
      {Topic::kTransition, "transition", true, "Transition", "reliable_stream", "sim -> learner"},
      {Topic::kEpisode, "episode", true, "EpisodeSummary", "reliable", "sim -> learner, any"},
      {Topic::kEnvSpec, "env_spec", true, "EnvSpec", "latched", "sim -> learner, policy"},
      {Topic::kPolicyWeights, "/qavatar/policy", false, "PolicyWeights", "latched",
       "learner / weights -> policy"},
      {Topic::kLearnerFeedback, "/qavatar/learner_feedback", false, "LearnerFeedback", "latched",
       "learner -> sims"},
      {Topic::kTrainingStatus, "/qavatar/status", false, "TrainingStatus", "reliable",
       "learner -> any"},
  };
  return t;
}

inline const Spec& spec(Topic t) {
  for (const Spec& s : table())
    if (s.topic == t) return s;
  throw std::logic_error("topic missing from the wire contract table");
}

// The ROS 2 name: "/<ns>/observation" for a per-arm topic (`ns` without slashes), the graph's
// name otherwise (`ns` unused).
inline std::string name(Topic t, const std::string& ns = {}) {
  const Spec& s = spec(t);
  return s.per_arm ? "/" + ns + "/" + s.name : s.name;
}

inline Qos qos(Topic t) { return Qos::from_name(spec(t).qos); }

// The UR ROS 2 driver's topics (docs/real_arm.md), with no namespace unless one is given:
// sensor_msgs/JointState from its joint_state_broadcaster, std_msgs/Float64MultiArray in rad/s
// to its forward velocity controller.
inline std::string ros2_joint_states(const std::string& ns) {
  return (ns.empty() ? "" : "/" + ns) + "/joint_states";
}
inline std::string ros2_velocity_commands(const std::string& ns) {
  return (ns.empty() ? "" : "/" + ns) + "/forward_velocity_controller/commands";
}

// rad/s of a joint at a normalised action of 1 (the sim's action scale; a policy node turning
// actions into ros2_control velocity commands uses the same).
constexpr double kActionVelocityScale = 0.5;

}  // namespace qavatar_msgs::topics
