#include "qavatar_msgs/node.hpp"

#include <atomic>
#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "qavatar_msgs/errors.hpp"

namespace fdds = eprosima::fastdds::dds;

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

}  // namespace

// Owns the participant and its one publisher and subscriber; entities hold a shared_ptr to it,
// so it is deleted after the last of them.
struct NodeImpl {
  std::string name;
  int domain_id = 0;
  Logger logger;
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  std::mutex mutex;
  std::map<std::string, fdds::TypeSupport> types;
  std::map<std::string, std::pair<fdds::Topic*, int>> topics;  // name -> topic, users

  explicit NodeImpl(const std::string& n) : name(n), logger(n) {}

  ~NodeImpl() {
    if (participant == nullptr) return;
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
};

namespace {

class DdsWriter final : public Writer {
 public:
  DdsWriter(std::shared_ptr<NodeImpl> node, std::string ros_topic, fdds::Topic* topic,
            fdds::DataWriter* writer)
      : node_(std::move(node)), ros_topic_(std::move(ros_topic)), topic_(topic), writer_(writer) {}
  ~DdsWriter() override {
    node_->publisher->delete_datawriter(writer_);
    node_->release_topic(topic_);
  }
  bool write(const void* sample) override {
    // Fast DDS's write takes void*, but does not modify the sample.
    return writer_->write(const_cast<void*>(sample));
  }
  size_t matched() const override {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return static_cast<size_t>(status.current_count);
  }
  bool wait_for_acknowledgments(std::chrono::duration<double> timeout) override {
    return writer_->wait_for_acknowledgments(to_dds_duration(timeout.count())) ==
           ReturnCode_t::RETCODE_OK;
  }
  const std::string& topic() const override { return ros_topic_; }

 private:
  std::shared_ptr<NodeImpl> node_;
  std::string ros_topic_;
  fdds::Topic* topic_;
  fdds::DataWriter* writer_;
};

class DdsReader final : public Reader, public fdds::DataReaderListener {
 public:
  DdsReader(std::shared_ptr<NodeImpl> node, std::string ros_topic, fdds::Topic* topic,
            const TypeFactory& factory, std::function<void(const void*)> on_sample)
      : node_(std::move(node)),
        ros_topic_(std::move(ros_topic)),
        topic_(topic),
        type_(factory()),
        on_sample_(std::move(on_sample)),
        sample_(type_->createData()) {}

  ~DdsReader() override {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      node_->subscriber->delete_datareader(reader_);
    }
    type_->deleteData(sample_);
    node_->release_topic(topic_);
  }

  void attach(fdds::DataReader* reader) { reader_ = reader; }

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++received_;
      try {
        on_sample_(sample_);
      } catch (const std::exception& e) {
        ++callback_errors_;
        node_->logger.warn_throttled(throttle_, "callback on ", ros_topic_, " failed: ", e.what(),
                                     " (", callback_errors_.load(), " so far)");
      }
    }
  }

  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    matched_ = static_cast<size_t>(status.current_count);
  }

  size_t matched() const override { return matched_; }
  uint64_t received() const override { return received_; }
  uint64_t callback_errors() const override { return callback_errors_; }
  const std::string& topic() const override { return ros_topic_; }

 private:
  std::shared_ptr<NodeImpl> node_;
  std::string ros_topic_;
  fdds::Topic* topic_;
  std::unique_ptr<fdds::TopicDataType> type_;
  std::function<void(const void*)> on_sample_;
  void* sample_;  // reused by every take (the listener thread is the only user)
  fdds::DataReader* reader_ = nullptr;
  std::atomic<size_t> matched_{0};
  std::atomic<uint64_t> received_{0};
  std::atomic<uint64_t> callback_errors_{0};
  Throttle throttle_{5.0};
};

}  // namespace
}  // namespace detail

Node::Node(const std::string& name, const NodeOptions& options)
    : impl_(std::make_shared<detail::NodeImpl>(name)) {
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
  impl_->participant = factory->create_participant(impl_->domain_id, qos);
  if (impl_->participant == nullptr) {
    throw std::runtime_error("node '" + name + "': cannot create a DDS participant on domain " +
                             std::to_string(impl_->domain_id));
  }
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

std::unique_ptr<detail::Writer> Node::make_writer(const std::string& topic, const char* type_name,
                                                  const detail::TypeFactory& factory,
                                                  const Qos& qos) {
  fdds::DataWriterQos wqos = impl_->publisher->get_default_datawriter_qos();
  if (!qos.xml_profile.empty()) {
    if (impl_->publisher->get_datawriter_qos_from_profile(qos.xml_profile, wqos) !=
        ReturnCode_t::RETCODE_OK) {
      throw ConfigError("unknown QoS profile '" + qos.xml_profile +
                        "' (no such data_writer profile in the loaded XML files)");
    }
  } else {
    detail::apply(qos, &wqos);
  }
  fdds::Topic* t = impl_->acquire_topic(topic, type_name, factory);
  fdds::DataWriter* writer = impl_->publisher->create_datawriter(t, wqos);
  if (writer == nullptr) {
    impl_->release_topic(t);
    throw std::runtime_error("node '" + impl_->name + "': cannot create a DataWriter on " + topic +
                             " (inconsistent QoS?)");
  }
  return std::make_unique<detail::DdsWriter>(impl_, topic, t, writer);
}

std::unique_ptr<detail::Reader> Node::make_reader(const std::string& topic, const char* type_name,
                                                  const detail::TypeFactory& factory,
                                                  const Qos& qos,
                                                  std::function<void(const void*)> on_sample) {
  fdds::DataReaderQos rqos = impl_->subscriber->get_default_datareader_qos();
  if (!qos.xml_profile.empty()) {
    if (impl_->subscriber->get_datareader_qos_from_profile(qos.xml_profile, rqos) !=
        ReturnCode_t::RETCODE_OK) {
      throw ConfigError("unknown QoS profile '" + qos.xml_profile +
                        "' (no such data_reader profile in the loaded XML files)");
    }
  } else {
    detail::apply(qos, &rqos);
  }
  fdds::Topic* t = impl_->acquire_topic(topic, type_name, factory);
  auto reader = std::make_unique<detail::DdsReader>(impl_, topic, t, factory, std::move(on_sample));
  fdds::DataReader* r = impl_->subscriber->create_datareader(t, rqos, reader.get());
  if (r == nullptr) {
    throw std::runtime_error("node '" + impl_->name + "': cannot create a DataReader on " + topic +
                             " (inconsistent QoS?)");
  }
  reader->attach(r);
  return reader;
}

}  // namespace qavatar_msgs
