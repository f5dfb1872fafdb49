#pragma once

// A hostile DDS client for system tests, written on plain Fast DDS (not our runtime), as an
// outsider would: writers that send raw bytes under any type name and topic (malformed CDR,
// other layouts under our type names, floods), with or without our layout hash, and a reader
// that matches and never takes. Test-only; used against sim_node now, the learner and policy
// nodes later.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <fastcdr/Cdr.h>

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Publisher;
class Subscriber;
class DataWriter;
class DataReader;
class Topic;
}  // namespace eprosima::fastdds::dds

namespace qavatar_system_tests {

// Polls `ok` every 10 ms until it holds (true) or `timeout` passes (false).
bool eventually(const std::function<bool()>& ok, std::chrono::duration<double> timeout);

// CDR payload as on the wire: little-endian encapsulation header, then what `fill` writes.
std::vector<uint8_t> cdr_payload(const std::function<void(eprosima::fastcdr::Cdr&)>& fill);

struct EndpointOptions {
  bool reliable = true;
  // USER_DATA; e.g. qavatar_msgs::type_hash_user_data(hash) to pass as one of ours.
  std::string user_data;
  // StalledReader: how many samples it keeps before it stops acknowledging.
  int32_t max_samples = 50;
};

class HostileParticipant {
 public:
  // UDPv4 only, like our nodes' default transport.
  explicit HostileParticipant(int domain);
  ~HostileParticipant();
  HostileParticipant(const HostileParticipant&) = delete;
  HostileParticipant& operator=(const HostileParticipant&) = delete;

  class RawWriter;
  class StalledReader;

  // `dds_topic` as on the wire ("rt/ur5e/action"); `type_name` any name (ours to impersonate).
  std::unique_ptr<RawWriter> raw_writer(const std::string& dds_topic, const std::string& type_name,
                                        const EndpointOptions& options = {});
  std::unique_ptr<StalledReader> stalled_reader(const std::string& dds_topic,
                                                const std::string& type_name,
                                                const EndpointOptions& options = {});

 private:
  eprosima::fastdds::dds::Topic* topic(const std::string& dds_topic, const std::string& type_name);
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
};

class HostileParticipant::RawWriter {
 public:
  ~RawWriter();
  // Sends `bytes` as the whole serialized payload (encapsulation header included, or not).
  bool send(const std::vector<uint8_t>& bytes);
  size_t matched() const;
  bool wait_for_matched(size_t n, double timeout_s) const;

 private:
  friend class HostileParticipant;
  RawWriter(eprosima::fastdds::dds::Publisher* publisher, eprosima::fastdds::dds::DataWriter* w)
      : publisher_(publisher), writer_(w) {}
  eprosima::fastdds::dds::Publisher* publisher_;
  eprosima::fastdds::dds::DataWriter* writer_;
};

// Matches, receives up to max_samples, never takes: a reliable writer to it stalls.
class HostileParticipant::StalledReader {
 public:
  ~StalledReader();
  size_t matched() const;

 private:
  friend class HostileParticipant;
  StalledReader(eprosima::fastdds::dds::Subscriber* subscriber,
                eprosima::fastdds::dds::DataReader* r)
      : subscriber_(subscriber), reader_(r) {}
  eprosima::fastdds::dds::Subscriber* subscriber_;
  eprosima::fastdds::dds::DataReader* reader_;
};

}  // namespace qavatar_system_tests
