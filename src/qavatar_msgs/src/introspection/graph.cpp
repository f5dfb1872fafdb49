#include "qavatar_msgs/introspection/graph.hpp"

#include <algorithm>
#include <map>
#include <set>

namespace qavatar_msgs::introspection {

std::string ros_topic_name(const std::string& dds_topic) {
  if (dds_topic.size() < 4 || dds_topic.compare(0, 3, "rt/") != 0) return "";
  return dds_topic.substr(2);
}

std::vector<TopicSummary> summarize_topics(const GraphSnapshot& graph) {
  std::map<std::string, TopicSummary> by_name;
  std::map<std::string, std::set<std::string>> types;
  auto add = [&](const GraphEndpoint& e, bool writer) {
    const std::string name = ros_topic_name(e.topic);
    if (name.empty()) return;
    TopicSummary& t = by_name[name];
    t.name = name;
    ++(writer ? t.publishers : t.subscribers);
    types[name].insert(e.type);
  };
  for (const auto& w : graph.writers) add(w, true);
  for (const auto& r : graph.readers) add(r, false);
  std::vector<TopicSummary> out;
  for (auto& [name, t] : by_name) {
    t.types.assign(types[name].begin(), types[name].end());
    out.push_back(t);
  }
  return out;
}

namespace {

std::vector<GraphEndpoint> on_topic(const std::vector<GraphEndpoint>& endpoints,
                                    const std::string& topic) {
  std::vector<GraphEndpoint> out;
  for (const auto& e : endpoints) {
    if (ros_topic_name(e.topic) == topic) out.push_back(e);
  }
  return out;
}

// "/ur5e/observation" -> {"ur5e"}: the namespace tokens of a topic (its name dropped).
std::vector<std::string> namespace_tokens(const std::string& topic) {
  std::vector<std::string> tokens;
  size_t start = 1;
  while (true) {
    const size_t slash = topic.find('/', start);
    if (slash == std::string::npos) break;
    tokens.push_back(topic.substr(start, slash - start));
    start = slash + 1;
  }
  return tokens;
}

}  // namespace

std::vector<GraphEndpoint> writers_on(const GraphSnapshot& graph, const std::string& topic) {
  return on_topic(graph.writers, topic);
}

std::vector<GraphEndpoint> readers_on(const GraphSnapshot& graph, const std::string& topic) {
  return on_topic(graph.readers, topic);
}

Qos reader_qos_for(const std::vector<GraphEndpoint>& writers, int32_t depth) {
  Qos q = Qos::reliable(depth);
  bool all_reliable = true;
  bool all_transient_local = !writers.empty();
  for (const auto& w : writers) {
    all_reliable = all_reliable && w.reliable;
    all_transient_local = all_transient_local && w.transient_local;
  }
  q.reliability = all_reliable ? Qos::Reliability::kReliable : Qos::Reliability::kBestEffort;
  q.durability =
      all_transient_local ? Qos::Durability::kTransientLocal : Qos::Durability::kVolatile;
  return q;
}

std::vector<std::string> node_names(const GraphSnapshot& graph, bool include_hidden) {
  std::vector<std::string> names;
  for (const auto& p : graph.participants) {
    if (!include_hidden && !p.name.empty() && p.name[0] == '_') continue;
    // What it publishes says where it lives; a pure subscriber is placed by what it reads.
    std::vector<std::string> topics;
    for (const auto* endpoints : {&graph.writers, &graph.readers}) {
      for (const auto& e : *endpoints) {
        const std::string t = ros_topic_name(e.topic);
        if (e.participant == p.guid_prefix && !t.empty()) topics.push_back(t);
      }
      if (!topics.empty()) break;
    }
    std::vector<std::string> common;
    for (size_t i = 0; i < topics.size(); ++i) {
      const std::vector<std::string> ns = namespace_tokens(topics[i]);
      if (i == 0) {
        common = ns;
        continue;
      }
      size_t k = 0;
      while (k < common.size() && k < ns.size() && common[k] == ns[k]) ++k;
      common.resize(k);
    }
    std::string full;
    for (const auto& token : common) full += "/" + token;
    names.push_back(full + "/" + (p.name.empty() ? std::string("(unnamed)") : p.name));
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace qavatar_msgs::introspection
