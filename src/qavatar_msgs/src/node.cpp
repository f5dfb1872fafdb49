#include "qavatar_msgs/node.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <fastrtps/utils/IPLocator.h>

#include "qavatar_msgs/call_watchdog.hpp"
#include "qavatar_msgs/discovery.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/security/enclave.hpp"
#include "qavatar_msgs/security/process_enclave.hpp"
#include "server_watch.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace qavatar_msgs {

int domain_id_from_environment() {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > 232) {
    throw ConfigError(std::string("ROS_DOMAIN_ID='") + env + "' is not an integer in 0..232");
  }
  return static_cast<int>(v);
}

namespace detail {

bool wait_until_count(const std::function<size_t()>& count, size_t n,
                      std::chrono::duration<double> timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (count() < n) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

namespace {

eprosima::fastrtps::Duration_t to_dds_duration(double seconds) {
  const auto sec = static_cast<int32_t>(seconds);
  return eprosima::fastrtps::Duration_t(sec, static_cast<uint32_t>((seconds - sec) * 1e9));
}

const char* policy_name(fdds::QosPolicyId_t id) {
  switch (id) {
    case fdds::DURABILITY_QOS_POLICY_ID:
      return "durability";
    case fdds::PRESENTATION_QOS_POLICY_ID:
      return "presentation";
    case fdds::DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case fdds::LATENCYBUDGET_QOS_POLICY_ID:
      return "latency budget";
    case fdds::OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case fdds::LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case fdds::RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID:
      return "destination order";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "data representation";
    default:
      return "another policy";
  }
}

std::vector<uint8_t> user_data_bytes(const char* type_hash) {
  const std::string text = type_hash_user_data(type_hash);
  return std::vector<uint8_t>(text.begin(), text.end());
}

template <typename EntityQos>
void apply(const Qos& q, EntityQos* qos) {
  qos->reliability().kind = q.reliability == Qos::Reliability::kReliable
                                ? fdds::RELIABLE_RELIABILITY_QOS
                                : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos->reliability().max_blocking_time = to_dds_duration(q.max_blocking_time_s);
  qos->durability().kind = q.durability == Qos::Durability::kTransientLocal
                               ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                               : fdds::VOLATILE_DURABILITY_QOS;
  if (q.history == Qos::History::kKeepAll) {
    qos->history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  } else {
    qos->history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos->history().depth = q.depth;
  }
  // Unbounded sequences (observations, weights): let Fast DDS grow payloads as needed.
  qos->endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

// The XML profiles behind the presets, loaded once per process: the shipped file, unless
// FASTRTPS_DEFAULT_PROFILES_FILE names the user's (which Fast DDS loaded itself). False when
// neither is there: the presets then use their fields (the same values).
bool presets_from_xml(fdds::DomainParticipantFactory* factory) {
  static const bool loaded = [factory] {
    const char* user = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
    if (user != nullptr && *user != '\0') return true;
    const char* shipped = QAVATAR_MSGS_QOS_PROFILES;
    return std::filesystem::exists(shipped) &&
           factory->load_XML_profiles_file(shipped) == ReturnCode_t::RETCODE_OK;
  }();
  return loaded;
}

// An endpoint's QoS: its named XML profile (an error when missing), else its preset's profile
// when the loaded files have it, else its fields. `source` says which.
template <typename EntityQos, typename FromProfile>
EntityQos resolve(const Qos& qos, EntityQos defaults, FromProfile from_profile, const char* kind,
                  std::string* source) {
  EntityQos out = defaults;
  if (!qos.xml_profile.empty()) {
    if (!from_profile(qos.xml_profile, out)) {
      throw ConfigError("unknown QoS profile '" + qos.xml_profile + "' (no such " + kind +
                        " profile in the loaded XML files)");
    }
    *source = "profile " + qos.xml_profile;
    return out;
  }
  if (!qos.preset.empty() && presets_from_xml(fdds::DomainParticipantFactory::get_instance()) &&
      from_profile("qavatar_" + qos.preset, out)) {
    *source = "profile qavatar_" + qos.preset;
    return out;
  }
  out = defaults;
  apply(qos, &out);
  *source = "code";
  return out;
}

template <typename EntityQos>
EffectiveQos summarize(const EntityQos& q, std::string source) {
  EffectiveQos e;
  e.reliable = q.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = q.durability().kind == fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  e.keep_all = q.history().kind == fdds::KEEP_ALL_HISTORY_QOS;
  e.depth = e.keep_all ? 0 : q.history().depth;
  e.max_blocking_time_s = static_cast<double>(q.reliability().max_blocking_time.seconds) +
                          1e-9 * q.reliability().max_blocking_time.nanosec;
  e.source = std::move(source);
  return e;
}

}  // namespace

// Owns the participant and its one publisher and subscriber; entities hold a shared_ptr to it,
// so it is deleted after the last of them.
struct NodeImpl;

// Discovery of other participants' writers: their announced layout hash (readers take samples
// only from writers announcing theirs) and who else publishes on the topics this node writes.
// Participants and readers are kept too, for Node::graph() (introspection).
class Discovery final : public fdds::DomainParticipantListener {
 public:
  explicit Discovery(NodeImpl* node) : node_(node) {}
  void on_participant_discovery(fdds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override;
  // DDS-Security: Fast DDS says only that a remote participant was refused, and its GUID.
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   rtps::ParticipantAuthenticationInfo&& info) override;

 private:
  NodeImpl* node_;
};

std::string prefix_text(const rtps::GuidPrefix_t& prefix) {
  std::ostringstream out;
  out << prefix;
  return out.str();
}

template <typename ProxyData>
GraphEndpoint graph_endpoint(const ProxyData& data) {
  GraphEndpoint e;
  e.topic = data.topicName().to_string();
  e.type = data.typeName().to_string();
  e.type_hash = type_hash_from_user_data(data.m_qos.m_userData.data_vec());
  e.participant = prefix_text(data.guid().guidPrefix);
  e.reliable = data.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = data.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
  return e;
}

struct NodeImpl {
  std::string name;
  int domain_id = 0;
  Logger logger;
  Discovery discovery{this};
  rtps::GuidPrefix_t own_prefix;
  // Discovery state, written by the discovery thread, read by listener threads.
  std::mutex discovery_mutex;
  std::map<rtps::GUID_t, GraphEndpoint> remote_writers;
  std::map<rtps::GUID_t, GraphEndpoint> remote_readers;
  std::map<rtps::GuidPrefix_t, std::string> remote_participants;  // prefix -> name
  std::map<std::string, int> local_writer_topics;  // DDS topic -> writers of this node
  Throttle foreign_writer_throttle{5.0};
  // DDS-Security (NodeOptions::enclave): what the enclave's permissions grant, for naming a
  // topic they refuse, and the peers that failed authentication.
  bool secured = false;
  std::string enclave;
  std::string permissions_file;
  security::Grant grant;
  std::atomic<uint64_t> unauthorized_peers{0};
  Throttle unauthorized_throttle{5.0};
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  std::mutex mutex;
  std::map<std::string, fdds::TypeSupport> types;
  std::map<std::string, std::pair<fdds::Topic*, int>> topics;  // name -> topic, users
  // Every writer call into DDS runs under it (NodeOptions::dds_call_timeout_s).
  std::unique_ptr<CallWatchdog> watchdog;
  // With ROS_DISCOVERY_SERVER: whether a server was reached (server_watch.hpp).
  std::unique_ptr<ServerWatch> server_watch;
  const std::string delete_call = "deleting the participant";  // what the watchdog names

  explicit NodeImpl(const std::string& n) : name(n), logger(n) {}

  ~NodeImpl() {
    if (participant == nullptr) return;
    // A writer deadlocked by a departed reader blocks its deletion too: watched like the
    // calls while running, so a node that finished its work cannot hang at exit.
    const auto call = watchdog->watch(delete_call);
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }

  fdds::Topic* acquire_topic(const std::string& ros_topic, const char* type_name,
                             const TypeFactory& factory) {
    const std::string topic_name = dds_topic_name(ros_topic);
    std::lock_guard<std::mutex> lock(mutex);
    if (types.count(type_name) == 0) {
      fdds::TypeSupport type(factory());
      if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("node '" + name + "': cannot register type " + type_name);
      }
      types.emplace(type_name, type);
    }
    auto it = topics.find(topic_name);
    if (it != topics.end()) {
      if (it->second.first->get_type_name() != type_name) {
        throw ConfigError("topic '" + ros_topic + "' already used with type " +
                          it->second.first->get_type_name() + ", requested " + type_name);
      }
      ++it->second.second;
      return it->second.first;
    }
    fdds::Topic* topic = participant->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) {
      throw std::runtime_error("node '" + name + "': cannot create topic " + topic_name);
    }
    topics.emplace(topic_name, std::make_pair(topic, 1));
    return topic;
  }

  void release_topic(fdds::Topic* topic) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = topics.find(topic->get_name());
    if (it == topics.end() || --it->second.second > 0) return;
    participant->delete_topic(topic);
    topics.erase(it);
  }

  // Whether samples of the writer behind `publication` may be decoded as a type whose layout
  // hash is `hash`. Writers of this participant are ours; any other must have announced the
  // same hash (an unannounced one is refused: its layout is unknown), unless
  // `accept_unannounced` (a foreign ROS 2 type, whose ROS 2 writers announce none). `*announced`
  // receives what it announced.
  bool writer_has_layout(const rtps::InstanceHandle_t& publication, const char* hash,
                         bool accept_unannounced, std::string* announced) {
    const rtps::GUID_t guid = rtps::iHandle2GUID(publication);
    if (guid.guidPrefix == own_prefix) return true;
    std::lock_guard<std::mutex> lock(discovery_mutex);
    auto it = remote_writers.find(guid);
    if (it == remote_writers.end()) {
      *announced = "(writer not discovered)";
      return false;
    }
    *announced = it->second.type_hash.empty() ? "(none)" : it->second.type_hash;
    if (it->second.type_hash.empty()) return accept_unannounced;
    return it->second.type_hash == hash;
  }

  size_t other_writers(const std::string& dds_topic) {
    std::lock_guard<std::mutex> lock(discovery_mutex);
    size_t n = 0;
    for (const auto& w : remote_writers) n += w.second.topic == dds_topic ? 1 : 0;
    return n;
  }

  void add_local_writer(const std::string& dds_topic, int delta) {
    std::lock_guard<std::mutex> lock(discovery_mutex);
    local_writer_topics[dds_topic] += delta;
  }
};

void Discovery::on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) {
  const rtps::GUID_t guid = info.info.guid();
  if (guid.guidPrefix == node_->own_prefix) return;
  const std::string topic = info.info.topicName().to_string();
  std::lock_guard<std::mutex> lock(node_->discovery_mutex);
  switch (info.status) {
    case rtps::WriterDiscoveryInfo::DISCOVERED_WRITER:
    case rtps::WriterDiscoveryInfo::CHANGED_QOS_WRITER: {
      const bool is_new = node_->remote_writers.count(guid) == 0;
      node_->remote_writers[guid] = graph_endpoint(info.info);
      auto own = node_->local_writer_topics.find(topic);
      if (is_new && own != node_->local_writer_topics.end() && own->second > 0) {
        std::ostringstream who;
        who << guid.guidPrefix;
        node_->logger.warn_throttled(node_->foreign_writer_throttle, "another participant (",
                                     who.str(), ") publishes on ", topic,
                                     ", which this node publishes: two nodes on one namespace?");
      }
      break;
    }
    default:  // removed, dropped or ignored
      node_->remote_writers.erase(guid);
      break;
  }
}

void Discovery::on_subscriber_discovery(fdds::DomainParticipant*,
                                        rtps::ReaderDiscoveryInfo&& info) {
  const rtps::GUID_t guid = info.info.guid();
  if (guid.guidPrefix == node_->own_prefix) return;
  std::lock_guard<std::mutex> lock(node_->discovery_mutex);
  if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) {
    node_->remote_readers.erase(guid);
  } else {
    node_->remote_readers[guid] = graph_endpoint(info.info);
  }
}

void Discovery::on_participant_discovery(fdds::DomainParticipant*,
                                         rtps::ParticipantDiscoveryInfo&& info) {
  const rtps::GuidPrefix_t prefix = info.info.m_guid.guidPrefix;
  if (prefix == node_->own_prefix) return;
  if (node_->server_watch) {
    const bool present = info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT ||
                         info.status == rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT;
    node_->server_watch->seen(prefix, present);
  }
  std::lock_guard<std::mutex> lock(node_->discovery_mutex);
  switch (info.status) {
    case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
    case rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT:
      node_->remote_participants[prefix] = info.info.m_participantName.to_string();
      break;
    default: {  // removed or dropped: its endpoints went with it
      node_->remote_participants.erase(prefix);
      for (auto* endpoints : {&node_->remote_writers, &node_->remote_readers}) {
        for (auto it = endpoints->begin(); it != endpoints->end();) {
          it = it->first.guidPrefix == prefix ? endpoints->erase(it) : std::next(it);
        }
      }
      break;
    }
  }
}

void Discovery::onParticipantAuthentication(fdds::DomainParticipant*,
                                            rtps::ParticipantAuthenticationInfo&& info) {
  if (info.status != rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) return;
  const uint64_t n = ++node_->unauthorized_peers;
  uint64_t suppressed = 0;
  if (node_->unauthorized_throttle.allow(&suppressed)) {
    node_->logger.warn("DDS-Security: participant ", prefix_text(info.guid.guidPrefix),
                       " failed authentication (", n,
                       " so far): no certificate of this keystore's identity CA, or refused "
                       "by its permissions");
  }
}

namespace {

class DdsWriter final : public Writer, public fdds::DataWriterListener {
 public:
  DdsWriter(std::shared_ptr<NodeImpl> node, std::string ros_topic, fdds::Topic* topic)
      : node_(std::move(node)), ros_topic_(std::move(ros_topic)), topic_(topic) {
    node_->add_local_writer(topic_->get_name(), +1);
  }
  ~DdsWriter() override {
    if (writer_ != nullptr) {
      const auto call = node_->watchdog->watch(delete_call_);
      writer_->set_listener(nullptr);
      node_->publisher->delete_datawriter(writer_);
    }
    node_->add_local_writer(topic_->get_name(), -1);
    node_->release_topic(topic_);
  }
  void attach(fdds::DataWriter* writer) { writer_ = writer; }
  bool write(const void* sample) override {
    const auto call = node_->watchdog->watch(publish_call_);
    // Fast DDS's write takes void*, but does not modify the sample.
    return writer_->write(const_cast<void*>(sample));
  }
  size_t matched() const override { return static_cast<size_t>(matched_status().current_count); }
  bool wait_for_acknowledgments(std::chrono::duration<double> timeout) override {
    const auto call = node_->watchdog->watch(ack_call_);
    return writer_->wait_for_acknowledgments(to_dds_duration(timeout.count())) ==
           ReturnCode_t::RETCODE_OK;
  }
  WriterStats stats() const override {
    WriterStats s;
    const fdds::PublicationMatchedStatus status = matched_status();
    s.readers_lost = static_cast<uint64_t>(std::max(0, status.total_count - status.current_count));
    s.incompatible_qos = incompatible_qos_;
    s.other_writers = node_->other_writers(topic_->get_name());
    return s;
  }
  const std::string& topic() const override { return ros_topic_; }

  fdds::PublicationMatchedStatus matched_status() const {
    const auto call = node_->watchdog->watch(status_call_);
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status;
  }

  void on_offered_incompatible_qos(fdds::DataWriter*,
                                   const fdds::OfferedIncompatibleQosStatus& status) override {
    incompatible_qos_ = static_cast<uint64_t>(status.total_count);
    node_->logger.warn_throttled(
        throttle_, "a reader of ", ros_topic_, " requested QoS this writer does not offer (",
        policy_name(status.last_policy_id), "); not matched (", status.total_count, " so far)");
  }

 private:
  std::shared_ptr<NodeImpl> node_;
  std::string ros_topic_;
  // What the watchdog names when one of these calls hangs.
  const std::string publish_call_ = "publish on " + ros_topic_,
                    status_call_ = "status of the writer of " + ros_topic_,
                    ack_call_ = "waiting for acknowledgements on " + ros_topic_,
                    delete_call_ = "deleting the writer of " + ros_topic_;
  fdds::Topic* topic_;
  fdds::DataWriter* writer_ = nullptr;
  std::atomic<uint64_t> incompatible_qos_{0};
  Throttle throttle_{5.0};
};

class DdsReader final : public Reader, public fdds::DataReaderListener {
 public:
  DdsReader(std::shared_ptr<NodeImpl> node, std::string ros_topic, fdds::Topic* topic,
            const char* type_hash, bool accept_unannounced, SampleHandler on_sample)
      : node_(std::move(node)),
        ros_topic_(std::move(ros_topic)),
        topic_(topic),
        type_hash_(type_hash),
        accept_unannounced_(accept_unannounced),
        on_sample_(std::move(on_sample)) {}

  ~DdsReader() override {
    if (reader_ != nullptr) {
      const auto call = node_->watchdog->watch(delete_call_);
      reader_->set_listener(nullptr);
      node_->subscriber->delete_datareader(reader_);
    }
    node_->release_topic(topic_);
  }

  void attach(fdds::DataReader* reader) { reader_ = reader; }

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (true) {
      // The registered type only copies bytes (wire.hpp), so take cannot throw on a hostile
      // payload; the guard is for anything else inside Fast DDS.
      ReturnCode_t rc;
      try {
        rc = reader->take_next_sample(&raw_, &info);
      } catch (const std::exception& e) {
        ++decode_failures_;
        node_->logger.warn_throttled(decode_throttle_, "taking a sample on ", ros_topic_,
                                     " failed: ", e.what());
        return;
      }
      if (rc != ReturnCode_t::RETCODE_OK) return;
      if (!info.valid_data) continue;
      handle(info);
    }
  }

  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    matched_ = static_cast<size_t>(status.current_count);
  }

  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& status) override {
    incompatible_qos_ = static_cast<uint64_t>(status.total_count);
    node_->logger.warn_throttled(
        qos_throttle_, "a writer of ", ros_topic_, " offers QoS this reader cannot accept (",
        policy_name(status.last_policy_id), "); not matched (", status.total_count, " so far)");
  }

  size_t matched() const override { return matched_; }
  ReaderStats stats() const override {
    ReaderStats s;
    s.received = received_;
    s.decode_failures = decode_failures_;
    s.type_mismatches = type_mismatches_;
    s.callback_errors = callback_errors_;
    s.incompatible_qos = incompatible_qos_;
    return s;
  }
  const std::string& topic() const override { return ros_topic_; }

 private:
  void handle(const fdds::SampleInfo& info) {
    std::string announced;
    if (!node_->writer_has_layout(info.publication_handle, type_hash_, accept_unannounced_,
                                  &announced)) {
      ++type_mismatches_;
      node_->logger.warn_throttled(type_throttle_, "rejected a sample on ", ros_topic_,
                                   ": its writer announces layout hash ", announced,
                                   ", this reader expects ", type_hash_, " (",
                                   type_mismatches_.load(), " so far)");
      return;
    }
    DecodeStatus status = DecodeStatus::kOk;
    try {
      status = on_sample_(raw_.bytes.data(), raw_.bytes.size());
    } catch (const std::exception& e) {
      callback_failed(e.what());
      return;
    } catch (...) {
      callback_failed("unknown exception");
      return;
    }
    if (status != DecodeStatus::kOk) {
      ++decode_failures_;
      node_->logger.warn_throttled(decode_throttle_, "rejected a sample on ", ros_topic_, " (",
                                   raw_.bytes.size(), " bytes): ", decode_status_name(status), " (",
                                   decode_failures_.load(), " so far)");
      return;
    }
    ++received_;
  }

  void callback_failed(const char* what) {
    ++received_;  // it decoded; the callback is what failed
    ++callback_errors_;
    node_->logger.warn_throttled(callback_throttle_, "callback on ", ros_topic_, " failed: ", what,
                                 " (", callback_errors_.load(), " so far)");
  }

  std::shared_ptr<NodeImpl> node_;
  std::string ros_topic_;
  const std::string delete_call_ = "deleting the reader of " + ros_topic_;
  fdds::Topic* topic_;
  const char* type_hash_;
  const bool accept_unannounced_;
  SampleHandler on_sample_;
  RawSample raw_;  // reused by every take (the listener thread is the only user)
  fdds::DataReader* reader_ = nullptr;
  std::atomic<size_t> matched_{0};
  std::atomic<uint64_t> received_{0};
  std::atomic<uint64_t> decode_failures_{0};
  std::atomic<uint64_t> type_mismatches_{0};
  std::atomic<uint64_t> callback_errors_{0};
  std::atomic<uint64_t> incompatible_qos_{0};
  Throttle callback_throttle_{5.0}, decode_throttle_{5.0}, type_throttle_{5.0}, qos_throttle_{5.0};
};

}  // namespace
}  // namespace detail

namespace {

// DDS-Security from the environment (enclave.hpp), checked before the participant exists: with
// Enforce a missing or invalid enclave is a ConfigError naming the file and the reason; with
// Permissive the node warns and starts unsecured, as ROS 2 nodes do.
void apply_security(detail::NodeImpl& node, const NodeOptions& options,
                    fdds::DomainParticipantQos& qos) {
  const std::string argument =
      !options.enclave.empty() ? options.enclave : security::process_enclave();
  const auto config = security::SecurityConfig::from_environment(argument);
  if (!config.enabled) return;
  try {
    if (config.keystore.empty()) {
      throw ConfigError("ROS_SECURITY_ENABLE=true, but ROS_SECURITY_KEYSTORE names no keystore");
    }
    const auto files = security::EnclaveFiles::in(config.keystore, config.enclave);
    node.grant = security::check_enclave(files, config.enclave, node.domain_id, std::time(nullptr));
    for (const auto& [name, value] : security::participant_properties(files)) {
      qos.properties().properties().emplace_back(name, value);
    }
    node.secured = true;
    node.enclave = config.enclave;
    node.permissions_file = files.permissions;
  } catch (const ConfigError& e) {
    if (config.enforce) throw;
    node.logger.warn(e.what(), "; ROS_SECURITY_STRATEGY is not Enforce: starting WITHOUT security");
  }
}

// With security on, a topic the enclave's permissions refuse is named here, before Fast DDS
// refuses it with a log line of its own.
void check_permitted(const detail::NodeImpl& node, const std::string& ros_topic,
                     const std::string& dds_topic, bool publish) {
  if (!node.secured || node.grant.allows(node.domain_id, dds_topic, publish)) return;
  throw ConfigError("node '" + node.name + "': enclave " + node.enclave + ": " +
                    node.permissions_file + " does not allow " +
                    (publish ? "publishing " : "subscribing to ") + ros_topic + " (" + dds_topic +
                    "): topic not permitted");
}

// ROS_DISCOVERY_SERVER (docs/node_graph.md, "Across hosts"): Fast DDS makes every participant a
// client of those servers itself; the value is checked here with the same parser, so that a
// malformed one is a usage error naming it instead of a node that silently discovers nothing.
// A super client (the CLI) is configured here: Fast DDS 2.9 reads no ROS_SUPER_CLIENT.
// Whether servers are set.
bool apply_discovery_server(detail::NodeImpl& node, const NodeOptions& options, double lease_s,
                            fdds::DomainParticipantQos& qos) {
  const char* env = std::getenv("ROS_DISCOVERY_SERVER");
  if (env == nullptr || *env == '\0') return false;
  eprosima::fastdds::rtps::RemoteServerList_t servers;
  if (!eprosima::fastdds::rtps::load_environment_server_info(servers) || servers.empty()) {
    throw ConfigError(std::string("ROS_DISCOVERY_SERVER '") + env +
                      "' is not a list of servers HOST[:PORT] separated by ';', one per "
                      "position (its server id), e.g. 10.0.0.2:11811 or ;10.0.0.3");
  }
  std::set<rtps::GuidPrefix_t> prefixes;
  for (const auto& server : servers) prefixes.insert(server.guidPrefix);
  // Within the participants' lease (Fast DDS: 20 s): first after 5 s (or the lease when shorter),
  // then every lease while unreached.
  const double lease = lease_s > 0 ? lease_s : 20.0;
  node.server_watch = std::make_unique<detail::ServerWatch>(
      node.logger, prefixes, env, std::chrono::duration<double>(std::min(5.0, lease)),
      std::chrono::duration<double>(lease));
  if (!options.discovery_super_client) return true;
  auto& builtin = qos.wire_protocol().builtin;
  builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::SUPER_CLIENT;
  builtin.discovery_config.m_DiscoveryServers = servers;
  return true;
}

// ROS_AUTOMATIC_DISCOVERY_RANGE, ROS_STATIC_PEERS and QAVATAR_DDS_LEASE_S (discovery.hpp).
// Fast DDS announces to the initial peers list, or to the multicast group when that list is
// empty; so a range without multicast listens on unicast only and lists its peers, a peer being
// the metatraffic ports of participant ids 0..kParticipantsPerPeer-1 on that host.
void apply_discovery_environment(detail::NodeImpl& node, const DiscoveryEnvironment& env,
                                 bool servers, fdds::DomainParticipantQos& qos) {
  auto& builtin = qos.wire_protocol().builtin;
  if (env.lease_s > 0) {
    builtin.discovery_config.leaseDuration = detail::to_dds_duration(env.lease_s);
    builtin.discovery_config.leaseDuration_announcementperiod =
        detail::to_dds_duration(env.lease_s / 4);
  }
  if (!env.customised()) return;
  if (servers) {
    node.logger.info("ROS_DISCOVERY_SERVER is set: ROS_AUTOMATIC_DISCOVERY_RANGE=",
                     range_name(env.range), " and ROS_STATIC_PEERS (", env.static_peers.size(),
                     " peers) are not used (the servers do the discovery)");
    return;
  }
  using rtps::IPLocator;
  const auto& port = qos.wire_protocol().port;
  const auto domain = static_cast<uint32_t>(node.domain_id);
  auto add_host = [&](const std::string& address) {
    for (uint32_t id = 0; id < static_cast<uint32_t>(kParticipantsPerPeer); ++id) {
      rtps::Locator_t peer;
      IPLocator::setIPv4(peer, address);
      peer.port = port.getUnicastPort(domain, id);
      builtin.initialPeersList.push_back(peer);
    }
  };
  if (env.range == DiscoveryEnvironment::Range::kSubnet) {
    rtps::Locator_t group;  // the multicast announcements the peers would otherwise replace
    IPLocator::setIPv4(group, "239.255.0.1");
    group.port = port.getMulticastPort(domain);
    builtin.initialPeersList.push_back(group);
  } else {
    // Unicast metatraffic on every interface at this participant's port (port 0: Fast DDS
    // fills it in), no multicast locator, so nothing is sent to or heard from the group.
    rtps::Locator_t any;
    IPLocator::setIPv4(any, "0.0.0.0");
    builtin.metatrafficMulticastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.push_back(any);
    if (env.range == DiscoveryEnvironment::Range::kLocalhost) add_host("127.0.0.1");
  }
  for (const auto& p : env.static_peers) add_host(p);
}

// NodeOptions::dds_call_timeout_s, resolved: negative means the environment's, else 30 s.
double dds_call_timeout(const NodeOptions& options) {
  if (options.dds_call_timeout_s >= 0) return options.dds_call_timeout_s;
  const char* env = std::getenv("QAVATAR_DDS_CALL_TIMEOUT_S");
  if (env == nullptr || *env == '\0') return 30.0;
  char* end = nullptr;
  const double s = std::strtod(env, &end);
  if (*end != '\0' || !(s >= 0) || s > 3600) {
    throw ConfigError(std::string("QAVATAR_DDS_CALL_TIMEOUT_S '") + env +
                      "' is not seconds in 0..3600");
  }
  return s;
}

}  // namespace

Node::Node(const std::string& name, const NodeOptions& options)
    : impl_(std::make_shared<detail::NodeImpl>(name)) {
  // Fast DDS 2.9 can deadlock in a writer when a reader leaves (call_watchdog.hpp): nothing in
  // the process can recover, and an orderly exit would block on the same locks.
  const Logger* log = &impl_->logger;
  impl_->watchdog = std::make_unique<CallWatchdog>(
      std::chrono::duration<double>(dds_call_timeout(options)),
      [log](const std::string& what, double seconds) {
        log->error("a DDS call (", what, ") has not returned for ", static_cast<int>(seconds),
                   " s: Fast DDS deadlocked (a known 2.9 bug when a reader leaves); exiting with "
                   "code ",
                   kExitDdsHung, " so that a launcher can respawn this node");
        std::_Exit(kExitDdsHung);
      });
  impl_->domain_id = options.domain_id >= 0 ? options.domain_id : domain_id_from_environment();
  if (impl_->domain_id > 232) {
    throw ConfigError("domain id " + std::to_string(impl_->domain_id) + " is not in 0..232");
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (!options.qos_profiles_file.empty() &&
      factory->load_XML_profiles_file(options.qos_profiles_file) != ReturnCode_t::RETCODE_OK) {
    throw ConfigError("cannot load Fast DDS XML profiles file '" + options.qos_profiles_file + "'");
  }
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(name);
  std::string transport = options.transport;
  if (transport.empty()) {
    const char* env = std::getenv("QAVATAR_DDS_TRANSPORT");
    transport = env != nullptr && *env != '\0' ? env : "udp";
  }
  if (transport == "udp") {
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  } else if (transport != "builtin") {
    throw ConfigError("unknown DDS transport '" + transport + "' (known: udp, builtin)");
  }
  const auto discovery = DiscoveryEnvironment::from_environment();
  const bool servers = apply_discovery_server(*impl_, options, discovery.lease_s, qos);
  apply_discovery_environment(*impl_, discovery, servers, qos);
  apply_security(*impl_, options, qos);
  // Discovery callbacks only; data statuses stay with each reader's and writer's listener.
  impl_->participant = factory->create_participant(impl_->domain_id, qos, &impl_->discovery,
                                                   fdds::StatusMask::none());
  if (impl_->participant == nullptr) {
    throw std::runtime_error("node '" + name + "': cannot create a DDS participant on domain " +
                             std::to_string(impl_->domain_id));
  }
  impl_->own_prefix = impl_->participant->guid().guidPrefix;
  impl_->publisher = impl_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber = impl_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (impl_->publisher == nullptr || impl_->subscriber == nullptr) {
    throw std::runtime_error("node '" + name + "': cannot create DDS publisher/subscriber");
  }
}

Node::~Node() = default;

const std::string& Node::name() const { return impl_->name; }
int Node::domain_id() const { return impl_->domain_id; }
const Logger& Node::logger() const { return impl_->logger; }

SecurityStatus Node::security() const {
  return {impl_->secured, impl_->enclave, impl_->unauthorized_peers.load()};
}

GraphSnapshot Node::graph() const {
  GraphSnapshot g;
  std::lock_guard<std::mutex> lock(impl_->discovery_mutex);
  for (const auto& p : impl_->remote_participants) {
    g.participants.push_back({detail::prefix_text(p.first), p.second});
  }
  for (const auto& w : impl_->remote_writers) g.writers.push_back(w.second);
  for (const auto& r : impl_->remote_readers) g.readers.push_back(r.second);
  return g;
}

namespace {

fdds::DataWriterQos writer_qos(const detail::NodeImpl& node, const Qos& qos, std::string* source) {
  auto* pub = node.publisher;
  return detail::resolve(
      qos, pub->get_default_datawriter_qos(),
      [pub](const std::string& name, fdds::DataWriterQos& q) {
        return pub->get_datawriter_qos_from_profile(name, q) == ReturnCode_t::RETCODE_OK;
      },
      "data_writer", source);
}

fdds::DataReaderQos reader_qos(const detail::NodeImpl& node, const Qos& qos, std::string* source) {
  auto* sub = node.subscriber;
  return detail::resolve(
      qos, sub->get_default_datareader_qos(),
      [sub](const std::string& name, fdds::DataReaderQos& q) {
        return sub->get_datareader_qos_from_profile(name, q) == ReturnCode_t::RETCODE_OK;
      },
      "data_reader", source);
}

}  // namespace

EffectiveQos Node::effective_writer_qos(const Qos& qos) const {
  std::string source;
  const fdds::DataWriterQos q = writer_qos(*impl_, qos, &source);
  return detail::summarize(q, source);
}

EffectiveQos Node::effective_reader_qos(const Qos& qos) const {
  std::string source;
  const fdds::DataReaderQos q = reader_qos(*impl_, qos, &source);
  return detail::summarize(q, source);
}

std::unique_ptr<detail::Writer> Node::make_writer(const std::string& topic, const TypeInfo& type,
                                                  const Qos& qos) {
  std::string source;
  fdds::DataWriterQos wqos = writer_qos(*impl_, qos, &source);
  wqos.user_data().data_vec(detail::user_data_bytes(type.hash));
  check_permitted(*impl_, topic, dds_topic_name(topic), /*publish=*/true);
  fdds::Topic* t = impl_->acquire_topic(topic, type.name, type.factory);
  auto writer = std::make_unique<detail::DdsWriter>(impl_, topic, t);
  fdds::DataWriter* w = impl_->publisher->create_datawriter(t, wqos, writer.get());
  if (w == nullptr) {
    throw std::runtime_error("node '" + impl_->name + "': cannot create a DataWriter on " + topic +
                             " (inconsistent QoS?)");
  }
  writer->attach(w);
  return writer;
}

std::unique_ptr<detail::Reader> Node::make_reader(const std::string& topic, const TypeInfo& type,
                                                  const Qos& qos, detail::SampleHandler on_sample) {
  std::string source;
  fdds::DataReaderQos rqos = reader_qos(*impl_, qos, &source);
  rqos.user_data().data_vec(detail::user_data_bytes(type.hash));
  check_permitted(*impl_, topic, dds_topic_name(topic), /*publish=*/false);
  fdds::Topic* t = impl_->acquire_topic(topic, type.name, type.factory);
  auto reader = std::make_unique<detail::DdsReader>(impl_, topic, t, type.hash,
                                                    type.accept_unannounced, std::move(on_sample));
  fdds::DataReader* r = impl_->subscriber->create_datareader(t, rqos, reader.get());
  if (r == nullptr) {
    throw std::runtime_error("node '" + impl_->name + "': cannot create a DataReader on " + topic +
                             " (inconsistent QoS?)");
  }
  reader->attach(r);
  return reader;
}

}  // namespace qavatar_msgs
