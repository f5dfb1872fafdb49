#include "qavatar_msgs/security/process_enclave.hpp"

#include <mutex>

namespace qavatar_msgs::security {
namespace {
std::mutex g_mutex;
std::string g_enclave;
}  // namespace

void set_process_enclave(const std::string& enclave) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_enclave = enclave;
}

std::string process_enclave() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_enclave;
}

}  // namespace qavatar_msgs::security
