#include "qavatar_msgs/qos.hpp"

#include "qavatar_msgs/errors.hpp"

namespace qavatar_msgs {

Qos Qos::sensor_data() {
  Qos q;
  q.reliability = Reliability::kBestEffort;
  q.depth = 5;
  q.preset = "sensor_data";
  return q;
}

Qos Qos::reliable(int32_t depth) {
  Qos q;
  q.depth = depth;
  if (depth == Qos().depth) q.preset = "reliable";  // another depth is a QoS of its own
  return q;
}

Qos Qos::reliable_keep_all() {
  Qos q;
  q.history = History::kKeepAll;
  q.preset = "reliable_keep_all";
  return q;
}

Qos Qos::reliable_stream() {
  Qos q;
  q.depth = kStreamDepth;
  q.preset = "reliable_stream";
  return q;
}

Qos Qos::latched() {
  Qos q;
  q.durability = Durability::kTransientLocal;
  q.depth = 1;
  q.preset = "latched";
  return q;
}

std::vector<std::string> Qos::preset_names() {
  return {"sensor_data", "reliable", "reliable_keep_all", "reliable_stream", "latched"};
}

Qos Qos::from_name(const std::string& name) {
  if (name == "sensor_data") return sensor_data();
  if (name == "reliable") return reliable();
  if (name == "reliable_keep_all") return reliable_keep_all();
  if (name == "reliable_stream") return reliable_stream();
  if (name == "latched") return latched();
  const std::string prefix = "profile:";
  if (name.compare(0, prefix.size(), prefix) == 0 && name.size() > prefix.size()) {
    Qos q;
    q.xml_profile = name.substr(prefix.size());
    return q;
  }
  std::string known;
  for (const auto& n : preset_names()) known += n + ", ";
  throw ConfigError("unknown QoS profile '" + name + "' (known: " + known +
                    "or profile:<name> from a Fast DDS XML file)");
}

std::string dds_topic_name(const std::string& ros_name) {
  auto bad = [&](const std::string& why) {
    return ConfigError("invalid topic name '" + ros_name + "': " + why);
  };
  if (ros_name.empty()) throw bad("empty");
  if (ros_name[0] != '/') throw bad("must be absolute (start with '/')");
  if (ros_name.size() == 1 || ros_name.back() == '/') throw bad("must not end with '/'");
  for (size_t i = 0; i < ros_name.size(); ++i) {
    const char c = ros_name[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '/';
    if (!ok) throw bad(std::string("character '") + c + "' is not allowed");
    if (c == '/' && i + 1 < ros_name.size() && ros_name[i + 1] == '/') throw bad("contains '//'");
    if (c == '/' && i + 1 < ros_name.size() && ros_name[i + 1] >= '0' && ros_name[i + 1] <= '9') {
      throw bad("a token must not start with a digit");
    }
  }
  return "rt" + ros_name;
}

}  // namespace qavatar_msgs
