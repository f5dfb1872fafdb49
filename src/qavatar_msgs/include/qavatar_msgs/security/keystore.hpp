#pragma once

// A keystore in sros2's layout (docs/security.md), so that a ROS 2 user's `ros2 security`
// habits and files carry over:
//   public/ca.cert.pem          the CA; identity_ca.cert.pem and permissions_ca.cert.pem link to it
//   private/ca.key.pem          its key (0600); identity_ca.key.pem, permissions_ca.key.pem link
//   enclaves/governance.xml     the domain's rules (everything encrypted, no unauthenticated
//   enclaves/governance.p7s     participants, join access control), signed by the permissions CA
//   enclaves/<enclave path>/    key.pem (0600), cert.pem (CN=<enclave>), links to the two CA
//                               certificates and governance.p7s, permissions.xml and its
//                               signed permissions.p7s
// Keys are prime256v1 (DDS-Security 9.3.1), certificates X.509 v3 signed with SHA-256, valid
// 3650 days unless asked otherwise; documents are S/MIME (PKCS#7, detached, text/plain).
// Every error is a ConfigError naming the file or enclave and what is wrong.
#include <ctime>
#include <string>
#include <vector>

namespace qavatar_msgs::security {

// When a new certificate is valid: from `not_before` (seconds since the epoch; 0: now) for
// `days` days.
struct Validity {
  std::time_t not_before = 0;
  int days = 3650;
};

// Whether `dir` holds a keystore (the CA's files and the signed governance).
bool is_keystore(const std::string& dir);
// A ROS 2 enclave name: "/" or /segment[/segment...], segments of [A-Za-z0-9_] that do not
// start with a digit. Throws ConfigError saying what is wrong.
void check_enclave_name(const std::string& enclave);
// The enclave's directory: <keystore>/enclaves/<enclave without its leading slash>.
std::string enclave_dir(const std::string& keystore, const std::string& enclave);

// Creates the keystore at `dir` (refused when one is there). The CA's subject is CN=sros2CA.
void create_keystore(const std::string& dir, int domain_id, const Validity& validity = {});
// Creates (or completes) the enclave: key and certificate unless present (`renew`: always new
// ones), links, and permissions signed for the certificate's validity. Without a
// permissions.xml yet, the permissions allow every topic (sros2's default); with one, its
// rules are kept and re-signed for the certificate's validity.
void create_enclave(const std::string& keystore, const std::string& enclave, int domain_id,
                    const Validity& validity = {}, bool renew = false);
// Writes the enclave's permissions from its <enclave> of the sros2 policy file and signs them.
void create_permission(const std::string& keystore, const std::string& enclave,
                       const std::string& policy_file, int domain_id);
// The keystore's enclaves (every directory under enclaves/ holding a key.pem), sorted.
std::vector<std::string> list_enclaves(const std::string& keystore);

}  // namespace qavatar_msgs::security
