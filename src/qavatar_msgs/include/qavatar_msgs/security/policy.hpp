#pragma once

// The two XML documents of DDS-Security access control, as sros2 writes and reads them:
// - a policy (sros2's format, version 0.2.0, what ROS 2 users write): per enclave, profiles of
//   ROS 2 topic, service and action names with publish/subscribe/... ALLOW or DENY;
// - a permissions document (OMG DDS-Security 1.1, 9.4.1.3): per subject, its validity and
//   ordered allow/deny rules over DDS topic names, which is what Fast DDS enforces.
// A policy becomes permissions by sros2's mapping of names: topic /a/b -> rt/a/b, service
// /s -> rq/sRequest and rr/sReply, action /x -> its five rq/rr/rt topics.
#include <ctime>
#include <string>
#include <vector>

namespace qavatar_msgs::security {

// One rule: over which domains, which DDS topic patterns (fnmatch, as Fast DDS matches them)
// it allows or denies to publish and to subscribe.
struct Rule {
  bool allow = true;
  std::vector<std::pair<int, int>> domains;  // inclusive ranges
  std::vector<std::string> publish, subscribe;
};

// A grant: the rules of one enclave (its certificate's subject is CN=<enclave>).
struct Grant {
  std::string name;          // the enclave path, e.g. /ur5e/sim
  std::string subject_name;  // CN=/ur5e/sim
  std::time_t not_before = 0, not_after = 0;
  std::vector<Rule> rules;  // in order: the first that matches decides
  bool default_allow = false;

  // Whether this grant lets a participant on `domain` publish (or subscribe to) `dds_topic`.
  bool allows(int domain, const std::string& dds_topic, bool publish) const;
};

// The grant of `enclave` from the sros2 policy file `path`, its rules' domains set to
// `domain_id`. Malformed XML, an element or qualifier sros2's schema does not have, or an
// enclave the file does not list: ConfigError naming the file and the line.
Grant grant_from_policy(const std::string& path, const std::string& enclave, int domain_id);
// The enclave paths a policy file lists, in its order.
std::vector<std::string> policy_enclaves(const std::string& path);

// The permissions document of `grants` (sros2's layout; validity in ISO 8601 UTC).
std::string permissions_xml(const std::vector<Grant>& grants);
// Parses a permissions document (`source` names it in errors).
std::vector<Grant> parse_permissions(const std::string& xml, const std::string& source);

// ISO 8601 UTC "YYYY-MM-DDTHH:MM:SS" <-> seconds since the epoch (ConfigError on bad text).
std::string iso_utc(std::time_t t);
std::time_t parse_iso_utc(const std::string& text, const std::string& where);

}  // namespace qavatar_msgs::security
