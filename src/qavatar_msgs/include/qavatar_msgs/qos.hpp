#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace qavatar_msgs {

// Transport-free description of a topic's QoS; the runtime turns it into Fast DDS QoS.
// Presets are named like ROS 2's rclcpp presets.
struct Qos {
  enum class Reliability { kBestEffort, kReliable };
  enum class Durability { kVolatile, kTransientLocal };
  enum class History { kKeepLast, kKeepAll };

  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  History history = History::kKeepLast;
  int32_t depth = 10;                // keep-last depth
  double max_blocking_time_s = 0.1;  // how long a reliable publish may wait for room
  // When non-empty, the writer/reader QoS come from this profile of the loaded Fast DDS XML
  // file instead of the fields above.
  std::string xml_profile;
  // The preset these values are ("reliable", ...; empty: values of one's own). A preset's
  // QoS comes from the profile "qavatar_<preset>" of the loaded XML files when they have one:
  // share/qavatar_msgs/dds/qavatar_qos.xml (config/dds/), or the file
  // FASTRTPS_DEFAULT_PROFILES_FILE names instead; the fields above are the same values, used when
  // no file has the profile.
  std::string preset;

  // Sensor streams: latest values matter, loss is fine (best effort, keep last 5).
  static Qos sensor_data();
  // Commands and events: reliable, keep last `depth`.
  static Qos reliable(int32_t depth = 10);
  // Data that must never be lost (transitions): reliable, keep all; a full history blocks the
  // publisher (back-pressure) instead of overwriting.
  static Qos reliable_keep_all();
  // A lossless stream whose writer never blocks (transitions under the learner protocol):
  // reliable, keep last kStreamDepth. A reader that never takes cannot stall the writer, as
  // it can with keep all; the oldest sample is overwritten instead, and the application
  // repairs what its reader missed (the learner asks the sim to re-send: docs/node_graph.md).
  static Qos reliable_stream();
  static constexpr int32_t kStreamDepth = 1024;
  // Latched state (policy weights): reliable, transient local, keep last 1; late joiners get
  // the last sample.
  static Qos latched();
  // A preset by name ("sensor_data", "reliable", "reliable_keep_all", "reliable_stream",
  // "latched"), or
  // "profile:<name>" for a profile of the loaded XML file; throws ConfigError naming the
  // unknown name and the known ones.
  static Qos from_name(const std::string& name);
  static std::vector<std::string> preset_names();
};

// What a writer or reader created with a Qos gets (Node::effective_writer_qos): from its
// preset's XML profile or from the fields.
struct EffectiveQos {
  bool reliable = true, transient_local = false, keep_all = false;
  int32_t depth = 0;  // keep-last depth (0 with keep all)
  double max_blocking_time_s = 0.0;
  std::string source;  // "profile qavatar_<preset>", "profile <xml_profile>" or "code"
};

// ROS 2 topic name ("/ur5e/observation") -> DDS topic name ("rt/ur5e/observation").
// Throws ConfigError for a name ROS 2 would reject (empty, relative, "//", bad characters).
std::string dds_topic_name(const std::string& ros_name);

}  // namespace qavatar_msgs
