#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "qavatar_msgs/logging.hpp"
#include "qavatar_msgs/qos.hpp"
#include "qavatar_msgs/type_support.hpp"
#include "qavatar_msgs/wire.hpp"

namespace qavatar_msgs {

struct NodeOptions {
  NodeOptions() = default;
  NodeOptions(int domain, std::string profiles_file = "", std::string transport_name = "")
      : domain_id(domain),
        qos_profiles_file(std::move(profiles_file)),
        transport(std::move(transport_name)) {}

  // DDS domain; -1 reads ROS_DOMAIN_ID (default 0). Valid range 0..232.
  int domain_id = -1;
  // Fast DDS XML profiles file to load before creating entities (empty: none).
  std::string qos_profiles_file;
  // "udp" (default): UDPv4 only, also on one host. "builtin": Fast DDS's own default (shared
  // memory + UDPv4). Empty: QAVATAR_DDS_TRANSPORT, else "udp". Shared-memory segments left by
  // a process killed with -9 can leave a restarted peer matched but deaf (Fast DDS 2.9), so
  // the default does not use them (src/qavatar_msgs/README.md, "Transport").
  std::string transport;
  // A call into DDS by one of this node's writers (publish, its status, waiting for
  // acknowledgements) running longer than this means Fast DDS deadlocked (call_watchdog.hpp):
  // the node logs it and exits with kExitDdsHung (3) so that a launcher respawns it. 0: never.
  // Negative: QAVATAR_DDS_CALL_TIMEOUT_S when set (tests shorten it), else 30 s.
  double dds_call_timeout_s = -1.0;
  // With ROS_DISCOVERY_SERVER: a super client (sees every participant and endpoint the servers
  // know, for introspection) instead of a client (only the endpoints it matches).
  bool discovery_super_client = false;
  // DDS-Security enclave (docs/security.md); empty: the process's (--enclave), else "/".
  // Used only when ROS_SECURITY_ENABLE=true; ROS_SECURITY_ENCLAVE_OVERRIDE wins.
  std::string enclave;
};

// This node's DDS-Security, as it started.
struct SecurityStatus {
  bool enabled = false;             // the participant authenticates, is access-controlled
  std::string enclave;              // and encrypts, with this enclave's files
  uint64_t unauthorized_peers = 0;  // remote participants that failed authentication
};

// What a subscription accepted and rejected, each drop class on its own (all since creation).
struct ReaderStats {
  uint64_t received = 0;          // decoded and handed to the callback
  uint64_t decode_failures = 0;   // payloads that are not a valid T (see DecodeStatus)
  uint64_t type_mismatches = 0;   // samples of writers announcing another layout (or none)
  uint64_t callback_errors = 0;   // the callback threw
  uint64_t incompatible_qos = 0;  // writers on the topic whose QoS cannot match ours (requested)
};

struct WriterStats {
  uint64_t incompatible_qos = 0;  // readers on the topic whose QoS cannot match ours (offered)
  uint64_t readers_lost = 0;      // matched readers that went away (unmatched) since creation
  size_t other_writers = 0;       // writers of other participants on this topic right now
};

// What discovery has seen of the other participants of the domain (introspection:
// `qavatar topic list`, `qavatar node list`, the QoS `qavatar topic echo` matches).
struct GraphEndpoint {
  std::string topic;        // DDS topic name ("rt/ur5e/observation")
  std::string type;         // DDS type name ("qavatar_msgs::msg::dds_::Observation_")
  std::string type_hash;    // announced layout hash ("" when none)
  std::string participant;  // GUID prefix of its participant
  bool reliable = false;
  bool transient_local = false;
};

struct GraphParticipant {
  std::string guid_prefix;
  std::string name;  // DDS participant name (our nodes: the node name)
};

struct GraphSnapshot {
  std::vector<GraphParticipant> participants;  // without this node's own participant
  std::vector<GraphEndpoint> writers;
  std::vector<GraphEndpoint> readers;
};

namespace detail {
struct NodeImpl;
class Writer;
class Reader;
using TypeFactory = std::function<eprosima::fastdds::dds::TopicDataType*()>;
// Decodes one payload and, when it is valid, runs the callback on it.
using SampleHandler = std::function<DecodeStatus(const uint8_t* data, size_t size)>;
}  // namespace detail

// Domain id from ROS_DOMAIN_ID (0 when unset); throws ConfigError when it is not 0..232.
int domain_id_from_environment();

template <typename T>
class Publisher;
template <typename T>
class Subscription;

// One DDS participant per process, named after the node. Entities created from it keep the
// participant alive, so destruction order does not matter. Construction failures throw
// (ConfigError for bad options, std::runtime_error when DDS refuses an entity).
class Node {
 public:
  explicit Node(const std::string& name, const NodeOptions& options = {});
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const;
  int domain_id() const;
  const Logger& logger() const;
  // The other participants and their endpoints as discovered so far.
  GraphSnapshot graph() const;
  SecurityStatus security() const;
  // The QoS a writer / reader of this node created with `qos` gets (qos.hpp, EffectiveQos).
  EffectiveQos effective_writer_qos(const Qos& qos) const;
  EffectiveQos effective_reader_qos(const Qos& qos) const;

  // Every endpoint announces its type's layout hash in USER_DATA (see wire.hpp); readers take
  // samples only from writers announcing the same hash, and, for a foreign (ROS 2) type
  // (TypeSupportOf<T>::kForeign), also from writers announcing none.
  template <typename T>
  std::unique_ptr<Publisher<T>> create_publisher(const std::string& topic, const Qos& qos) {
    return std::unique_ptr<Publisher<T>>(new Publisher<T>(make_writer(topic, type_info<T>(), qos)));
  }

  // `callback` runs on a DDS listener thread, once per valid sample, in arrival order.
  // Nothing a peer sends can stop the node: a payload that does not decode, a writer with
  // another layout or incompatible QoS, and an exception the callback throws are each counted
  // (Subscription::stats()) and logged (throttled); the node keeps running.
  template <typename T>
  std::unique_ptr<Subscription<T>> create_subscription(const std::string& topic, const Qos& qos,
                                                       std::function<void(const T&)> callback) {
    return std::unique_ptr<Subscription<T>>(new Subscription<T>(make_reader(
        topic, type_info<T>(), qos, [cb = std::move(callback)](const uint8_t* data, size_t size) {
          T msg;
          const DecodeStatus s = decode(data, size, &msg);
          if (s == DecodeStatus::kOk) cb(msg);
          return s;
        })));
  }

 private:
  struct TypeInfo {
    const char* name;
    const char* hash;
    bool accept_unannounced;  // foreign types: writers without a hash are taken too
    detail::TypeFactory factory;
  };
  template <typename T>
  static TypeInfo type_info() {
    return {TypeSupportOf<T>::kName, TypeSupportOf<T>::kTypeHash, TypeSupportOf<T>::kForeign,
            [] { return new detail::WireType<T>(); }};
  }
  std::unique_ptr<detail::Writer> make_writer(const std::string& topic, const TypeInfo& type,
                                              const Qos& qos);
  std::unique_ptr<detail::Reader> make_reader(const std::string& topic, const TypeInfo& type,
                                              const Qos& qos, detail::SampleHandler on_sample);
  std::shared_ptr<detail::NodeImpl> impl_;
};

namespace detail {

// Untyped DataWriter handle; the typed Publisher<T> is a thin wrapper over it.
class Writer {
 public:
  virtual ~Writer() = default;
  virtual bool write(const void* sample) = 0;
  virtual size_t matched() const = 0;
  virtual bool wait_for_acknowledgments(std::chrono::duration<double> timeout) = 0;
  virtual WriterStats stats() const = 0;
  virtual const std::string& topic() const = 0;
};

class Reader {
 public:
  virtual ~Reader() = default;
  virtual size_t matched() const = 0;
  virtual ReaderStats stats() const = 0;
  virtual const std::string& topic() const = 0;
};

// Polls `count()` until it reaches `n` or the timeout passes.
bool wait_until_count(const std::function<size_t()>& count, size_t n,
                      std::chrono::duration<double> timeout);

}  // namespace detail

template <typename T>
class Publisher {
 public:
  // Reliable topics: false when the history stayed full for the QoS's max_blocking_time
  // (the caller decides whether to retry; nothing is overwritten). Best effort: always true
  // unless DDS fails.
  bool publish(const T& msg) { return writer_->write(&msg); }
  size_t matched() const { return writer_->matched(); }
  bool wait_for_matched(size_t n, std::chrono::duration<double> timeout) const {
    return detail::wait_until_count([this] { return matched(); }, n, timeout);
  }
  // Reliable topics: blocks until every matched reader acknowledged what was published.
  bool wait_for_acknowledgments(std::chrono::duration<double> timeout) {
    return writer_->wait_for_acknowledgments(timeout);
  }
  WriterStats stats() const { return writer_->stats(); }
  const std::string& topic() const { return writer_->topic(); }

 private:
  friend class Node;
  explicit Publisher(std::unique_ptr<detail::Writer> writer) : writer_(std::move(writer)) {}
  std::unique_ptr<detail::Writer> writer_;
};

template <typename T>
class Subscription {
 public:
  size_t matched() const { return reader_->matched(); }
  bool wait_for_matched(size_t n, std::chrono::duration<double> timeout) const {
    return detail::wait_until_count([this] { return matched(); }, n, timeout);
  }
  ReaderStats stats() const { return reader_->stats(); }
  uint64_t received() const { return reader_->stats().received; }
  uint64_t callback_errors() const { return reader_->stats().callback_errors; }
  const std::string& topic() const { return reader_->topic(); }

 private:
  friend class Node;
  explicit Subscription(std::unique_ptr<detail::Reader> reader) : reader_(std::move(reader)) {}
  std::unique_ptr<detail::Reader> reader_;
};

}  // namespace qavatar_msgs
