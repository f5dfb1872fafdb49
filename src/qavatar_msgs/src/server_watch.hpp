#pragma once

// For a client of discovery servers (ROS_DISCOVERY_SERVER): says whether one was reached. A
// warning after `first` and then every `period` while none is, a line when one is reached, a
// warning when the last one is lost. Fast DDS keeps retrying by itself; this makes an
// unreachable server visible instead of a node that silently discovers nothing.
#include <fastdds/rtps/common/GuidPrefix_t.hpp>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "qavatar_msgs/logging.hpp"

namespace qavatar_msgs::detail {

class ServerWatch {
 public:
  using Prefix = eprosima::fastrtps::rtps::GuidPrefix_t;
  // `servers`: their GUID prefixes; `text`: how to name them (the variable's value).
  ServerWatch(const Logger& log, std::set<Prefix> servers, std::string text,
              std::chrono::duration<double> first, std::chrono::duration<double> period);
  ~ServerWatch();
  ServerWatch(const ServerWatch&) = delete;
  ServerWatch& operator=(const ServerWatch&) = delete;

  // From discovery: participant `p` came (`present`) or went. Others than servers are ignored.
  void seen(const Prefix& p, bool present);

 private:
  void run();
  const Logger& log_;
  const std::set<Prefix> servers_;
  const std::string text_;
  const std::chrono::duration<double> first_, period_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::set<Prefix> reached_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace qavatar_msgs::detail
