#pragma once

// A node's security, configured as ROS 2 configures it: ROS_SECURITY_ENABLE=true turns it on,
// ROS_SECURITY_KEYSTORE names the keystore, ROS_SECURITY_STRATEGY is Enforce or Permissive,
// and the enclave is ROS_SECURITY_ENCLAVE_OVERRIDE, else the node's --enclave / -p enclave:=,
// else "/". Before a participant is created, the enclave's files are checked with OpenSSL as
// the DDS-Security plugins will check them, so that a refusal names the file, the enclave and
// the reason instead of a bare Fast DDS log line.
#include <ctime>
#include <string>
#include <utility>
#include <vector>

#include "qavatar_msgs/security/policy.hpp"

namespace qavatar_msgs::security {

struct SecurityConfig {
  bool enabled = false;
  bool enforce = false;  // Enforce: refuse to start without valid files; Permissive: warn, start
  std::string keystore;
  std::string enclave = "/";

  // From the environment; `enclave_argument` is the node's --enclave (empty: none). A
  // ROS_SECURITY_STRATEGY other than Enforce/Permissive is a ConfigError.
  static SecurityConfig from_environment(const std::string& enclave_argument);
};

// The files of one enclave, where the DDS-Security plugins read them.
struct EnclaveFiles {
  std::string dir, identity_ca, cert, key, permissions_ca, governance, permissions;
  static EnclaveFiles in(const std::string& keystore, const std::string& enclave);
};

// Checks an enclave's files at time `now` on `domain_id`: each present and readable, the
// certificate valid and signed by the identity CA, the key its key, governance and permissions
// signed by the permissions CA and unaltered, a grant for the certificate's subject valid now.
// Returns that grant; ConfigError naming the file, the enclave and the reason otherwise.
Grant check_enclave(const EnclaveFiles& files, const std::string& enclave, int domain_id,
                    std::time_t now);

// Fast DDS's builtin plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC) on these files, as
// participant properties.
std::vector<std::pair<std::string, std::string>> participant_properties(const EnclaveFiles& files);

}  // namespace qavatar_msgs::security
