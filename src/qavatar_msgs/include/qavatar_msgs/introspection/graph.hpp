#pragma once

// The domain as the introspection verbs show it, computed from a Node's discovery snapshot.
#include <cstddef>
#include <string>
#include <vector>

#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/qos.hpp"

namespace qavatar_msgs::introspection {

// "rt/ur5e/observation" -> "/ur5e/observation"; "" for a topic without ROS 2's "rt/" prefix.
std::string ros_topic_name(const std::string& dds_topic);

struct TopicSummary {
  std::string name;                // ROS 2 name
  std::vector<std::string> types;  // DDS type names announced on it, sorted, unique
  size_t publishers = 0;
  size_t subscribers = 0;
};

// ROS 2-named topics (other DDS topics are left out), sorted by name.
std::vector<TopicSummary> summarize_topics(const GraphSnapshot& graph);

// The endpoints of `graph` on the ROS 2 topic `topic`.
std::vector<GraphEndpoint> writers_on(const GraphSnapshot& graph, const std::string& topic);
std::vector<GraphEndpoint> readers_on(const GraphSnapshot& graph, const std::string& topic);

// Reader QoS that matches every one of `writers`: reliable only if all are reliable,
// transient local only if all are (a transient-local reader would not match a volatile
// writer). Keep last `depth`.
Qos reader_qos_for(const std::vector<GraphEndpoint>& writers, int32_t depth = 100);

// Fully qualified node names ("/ur5e/sim_node"), sorted. The namespace is derived from the
// topics a participant publishes (else subscribes): their longest common namespace.
// Names starting with '_' (hidden, like the CLI's own) only with `include_hidden`.
std::vector<std::string> node_names(const GraphSnapshot& graph, bool include_hidden);

}  // namespace qavatar_msgs::introspection
