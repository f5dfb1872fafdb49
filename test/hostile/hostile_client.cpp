#include "hostile_client.hpp"

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace qavatar_system_tests {

namespace {

// A "type" whose samples are byte vectors copied verbatim into the payload.
class RawType final : public fdds::TopicDataType {
 public:
  explicit RawType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 1 << 20;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    const auto* bytes = static_cast<const std::vector<uint8_t>*>(data);
    if (bytes->size() > payload->max_size) return false;
    std::memcpy(payload->data, bytes->data(), bytes->size());
    payload->length = static_cast<uint32_t>(bytes->size());
    return true;
  }
  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    auto* bytes = static_cast<std::vector<uint8_t>*>(data);
    bytes->assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return
        [data] { return static_cast<uint32_t>(static_cast<std::vector<uint8_t>*>(data)->size()); };
  }
  void* createData() override { return new std::vector<uint8_t>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<uint8_t>*>(data); }
  bool getKey(void*, rtps::InstanceHandle_t*, bool) override { return false; }
};

template <typename Qos>
void set_common(const EndpointOptions& o, Qos* q) {
  q->reliability().kind =
      o.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q->endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (!o.user_data.empty()) {
    q->user_data().data_vec(std::vector<uint8_t>(o.user_data.begin(), o.user_data.end()));
  }
}

}  // namespace

bool eventually(const std::function<bool()>& ok, std::chrono::duration<double> timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!ok()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

std::vector<uint8_t> cdr_payload(const std::function<void(eprosima::fastcdr::Cdr&)>& fill) {
  std::vector<char> buffer(1 << 16);
  eprosima::fastcdr::FastBuffer fb(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  fill(cdr);
  const auto* begin = reinterpret_cast<const uint8_t*>(buffer.data());
  return std::vector<uint8_t>(begin, begin + cdr.getSerializedDataLength());
}

HostileParticipant::HostileParticipant(int domain) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name("hostile_client");
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.push_back(
      std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  participant_ = factory->create_participant(domain, qos);
  if (participant_ == nullptr) throw std::runtime_error("hostile client: no participant");
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
}

HostileParticipant::~HostileParticipant() {
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* HostileParticipant::topic(const std::string& dds_topic, const std::string& type_name) {
  if (participant_->find_type(type_name).empty()) {
    fdds::TypeSupport type(new RawType(type_name));
    type.register_type(participant_);
  }
  if (auto* d = participant_->lookup_topicdescription(dds_topic)) {
    return static_cast<fdds::Topic*>(d);
  }
  fdds::Topic* t = participant_->create_topic(dds_topic, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw std::runtime_error("hostile client: no topic " + dds_topic);
  return t;
}

std::unique_ptr<HostileParticipant::RawWriter> HostileParticipant::raw_writer(
    const std::string& dds_topic, const std::string& type_name, const EndpointOptions& options) {
  fdds::DataWriterQos q = publisher_->get_default_datawriter_qos();
  set_common(options, &q);
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 100;
  fdds::DataWriter* w = publisher_->create_datawriter(topic(dds_topic, type_name), q);
  if (w == nullptr) throw std::runtime_error("hostile client: no writer on " + dds_topic);
  return std::unique_ptr<RawWriter>(new RawWriter(publisher_, w));
}

std::unique_ptr<HostileParticipant::StalledReader> HostileParticipant::stalled_reader(
    const std::string& dds_topic, const std::string& type_name, const EndpointOptions& options) {
  fdds::DataReaderQos q = subscriber_->get_default_datareader_qos();
  set_common(options, &q);
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.resource_limits().max_samples = options.max_samples;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = options.max_samples;
  q.resource_limits().allocated_samples = options.max_samples;
  fdds::DataReader* r = subscriber_->create_datareader(topic(dds_topic, type_name), q);
  if (r == nullptr) throw std::runtime_error("hostile client: no reader on " + dds_topic);
  return std::unique_ptr<StalledReader>(new StalledReader(subscriber_, r));
}

HostileParticipant::RawWriter::~RawWriter() { publisher_->delete_datawriter(writer_); }

bool HostileParticipant::RawWriter::send(const std::vector<uint8_t>& bytes) {
  auto copy = bytes;
  return writer_->write(&copy);
}

size_t HostileParticipant::RawWriter::matched() const {
  fdds::PublicationMatchedStatus s;
  writer_->get_publication_matched_status(s);
  return static_cast<size_t>(s.current_count);
}

bool HostileParticipant::RawWriter::wait_for_matched(size_t n, double timeout_s) const {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (matched() < n) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

HostileParticipant::StalledReader::~StalledReader() { subscriber_->delete_datareader(reader_); }

size_t HostileParticipant::StalledReader::matched() const {
  fdds::SubscriptionMatchedStatus s;
  reader_->get_subscription_matched_status(s);
  return static_cast<size_t>(s.current_count);
}

}  // namespace qavatar_system_tests
