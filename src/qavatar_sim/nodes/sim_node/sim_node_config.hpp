#pragma once

// sim_node's parameters: declared with their ROS 2 names and read into one checked struct
// before any DDS entity exists (a bad combination exits 2 without touching the network).
#include <cstdint>
#include <string>

#include "qavatar_core/env.hpp"
#include "qavatar_msgs/learner_protocol.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_sim/driver_contract.hpp"
#include "qavatar_sim/tasks/task_config.hpp"

namespace qavatar_sim {

struct SimNodeConfig {
  uint32_t env_id = 0;
  std::string task = "door", robot = "ur5e";
  TaskConfig task_config;
  bool lockstep = true;
  driver_contract::Interface interface = driver_contract::Interface::kQavatar;
  std::string ns;       // topics under /<ns> (the robot's name when not set)
  std::string ros2_ns;  // the ros2_control topics' namespace: only one set explicitly
  int64_t episodes = 0;
  uint64_t seed = 0;
  double observation_resend_s = 1.0;
  size_t wait_for_subscribers = 0;
  std::string qos_profiles_file;
  double transition_queue_mib = 64.0;
  size_t transition_queue_bytes() const {
    return static_cast<size_t>(transition_queue_mib * 1024 * 1024);
  }
  bool exclusive = false;
  bool learner_protocol = false;
  std::string run;
  double learner_timeout_s = qavatar_msgs::learner_protocol::kDefaultLearnerTimeoutS;
  uint64_t credit_window = qavatar_msgs::learner_protocol::kDefaultCreditWindow;
  std::string role = "train";
  bool evaluation_role() const { return role == "evaluation"; }
  std::string prefix() const { return "/" + ns; }
};

void declare_sim_node_parameters(qavatar_msgs::Parameters& p);
// ConfigError naming the parameters for a combination that cannot run, or a namespace ROS 2
// would reject.
SimNodeConfig sim_node_config(const qavatar_msgs::Parameters& p);

// The start log line: what runs, how, and where its topics are.
std::string start_summary(const SimNodeConfig& c, const qavatar_core::EnvSpec& spec,
                          size_t arm_joints, int domain_id, size_t queue_bytes,
                          size_t transition_bytes);

}  // namespace qavatar_sim
