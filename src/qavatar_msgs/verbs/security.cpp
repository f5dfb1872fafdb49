// `qavatar security`: keystores, enclaves and permissions in sros2's layout and formats
// (docs/security.md), so that what a ROS 2 user knows from `ros2 security` carries over.
#include <ctime>
#include <iostream>

#include "cli.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/node.hpp"  // domain_id_from_environment: what sros2 writes for
#include "qavatar_msgs/security/enclave.hpp"
#include "qavatar_msgs/security/keystore.hpp"
#include "qavatar_msgs/security/policy.hpp"

namespace qm = qavatar_msgs;
namespace qs = qavatar_msgs::security;

namespace {

const char* kUsage =
    "usage: qavatar security create-keystore DIR [--days N]\n"
    "       qavatar security create-enclave DIR ENCLAVE [--days N] [--not-before T] [--renew]\n"
    "       qavatar security create-permission DIR ENCLAVE POLICY.xml\n"
    "       qavatar security list-enclaves DIR\n"
    "       qavatar security check-enclave DIR ENCLAVE\n"
    "\n"
    "DDS-Security files in sros2's layout (ros2 security): DIR/public (the CA's certificate),\n"
    "DIR/private (its key), DIR/enclaves (the signed governance, one directory per enclave).\n"
    "Governance and permissions are written for ROS_DOMAIN_ID (default 0), as sros2 does.\n"
    "  create-keystore     a CA (prime256v1) for identities and permissions, and the domain's\n"
    "                      governance: authentication required, discovery, liveliness and data\n"
    "                      encrypted, join access control on\n"
    "  create-enclave      the enclave's key (mode 0600) and certificate (CN=ENCLAVE), links to\n"
    "                      the CA certificates and governance, and permissions (every topic until\n"
    "                      create-permission narrows them; kept and re-signed when present)\n"
    "  create-permission   the enclave's permissions from its <enclave path=ENCLAVE> in an sros2\n"
    "                      policy file (ROS 2 topic names, mapped to their rt/ DDS names)\n"
    "  list-enclaves       the enclaves of the keystore, one per line\n"
    "  check-enclave       what a node checks before it joins: certificate, key, signatures,\n"
    "                      a grant valid now on ROS_DOMAIN_ID\n"
    "  --days N            validity of a new certificate (default 3650, sros2's)\n"
    "  --not-before T      start of its validity, YYYY-MM-DDTHH:MM:SS UTC (default now)\n"
    "  --renew             a new key and certificate even when the enclave has them (rotation)\n"
    "Exit codes: 0 success, 1 runtime failure, 2 usage error or a refused file.\n";

struct Positionals {
  std::vector<std::string> values;
  qs::Validity validity;
  bool renew = false;
};

Positionals parse(qm::verbs::ArgCursor& args, size_t count, bool certificates,
                  const std::string& verb) {
  Positionals p;
  std::string value;
  while (!args.done()) {
    if (certificates && args.option("--days", nullptr, &value)) {
      p.validity.days = static_cast<int>(qm::verbs::parse_count("--days", value, 1));
    } else if (certificates && verb == "create-enclave" &&
               args.option("--not-before", nullptr, &value)) {
      p.validity.not_before = qs::parse_iso_utc(value, "--not-before");
    } else if (verb == "create-enclave" && args.flag("--renew")) {
      p.renew = true;
    } else if (std::string(args.peek()).rfind("-", 0) == 0) {
      throw qm::verbs::unknown_argument("qavatar security " + verb, args.peek());
    } else {
      p.values.push_back(args.next());
    }
  }
  if (p.values.size() != count) {
    throw qm::ConfigError("qavatar security " + verb + " takes " + std::to_string(count) +
                          (count == 1 ? " argument" : " arguments") + ", not " +
                          std::to_string(p.values.size()) + " (see --help)");
  }
  return p;
}

int run(const std::string& verb, qm::verbs::ArgCursor& args) {
  if (verb == "create-keystore") {
    const Positionals p = parse(args, 1, true, verb);
    qs::create_keystore(p.values[0], qm::domain_id_from_environment(), p.validity);
    std::cout << "created keystore " << p.values[0] << "\n";
  } else if (verb == "create-enclave") {
    const Positionals p = parse(args, 2, true, verb);
    qs::create_enclave(p.values[0], p.values[1], qm::domain_id_from_environment(), p.validity,
                       p.renew);
    std::cout << "created enclave " << p.values[1] << " in "
              << qs::enclave_dir(p.values[0], p.values[1]) << "\n";
  } else if (verb == "create-permission") {
    const Positionals p = parse(args, 3, false, verb);
    qs::create_permission(p.values[0], p.values[1], p.values[2], qm::domain_id_from_environment());
    std::cout << "signed permissions of " << p.values[1] << " from " << p.values[2] << "\n";
  } else if (verb == "list-enclaves") {
    const Positionals p = parse(args, 1, false, verb);
    for (const auto& e : qs::list_enclaves(p.values[0])) std::cout << e << "\n";
  } else if (verb == "check-enclave") {
    const Positionals p = parse(args, 2, false, verb);
    qs::check_enclave_name(p.values[1]);
    const qs::Grant g =
        qs::check_enclave(qs::EnclaveFiles::in(p.values[0], p.values[1]), p.values[1],
                          qm::domain_id_from_environment(), std::time(nullptr));
    std::cout << "enclave " << p.values[1] << ": valid (" << g.subject_name << ", until "
              << qs::iso_utc(g.not_after) << " UTC)\n";
  } else if (verb.empty()) {
    throw qm::ConfigError("missing subcommand (see --help)");
  } else {
    throw qm::ConfigError("unknown subcommand '" + verb +
                          "' (known: create-keystore, create-enclave, create-permission, "
                          "list-enclaves, check-enclave)");
  }
  return qm::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar security", [&] {
    if (qm::verbs::asks_for_help(argc, argv)) {
      std::cout << kUsage;
      return qm::kExitSuccess;
    }
    qm::verbs::ArgCursor args(argc, argv, 2);
    return run(argc > 1 ? argv[1] : "", args);
  });
}
