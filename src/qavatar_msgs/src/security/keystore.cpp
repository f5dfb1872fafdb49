#include "qavatar_msgs/security/keystore.hpp"

#include <openssl/bn.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>

#include "openssl.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/security/policy.hpp"

namespace qavatar_msgs::security {
namespace fs = std::filesystem;
using namespace detail;

namespace {

const char* const kCaName = "sros2CA";  // sros2's CA subject, so its tools recognise ours

Key generate_key() {
  Key key(EVP_EC_gen("P-256"));  // prime256v1
  if (!key) throw std::runtime_error("OpenSSL: cannot generate a key: " + openssl_errors());
  return key;
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (ext == nullptr || X509_add_ext(cert, ext, -1) != 1) {
    X509_EXTENSION_free(ext);
    throw std::runtime_error("OpenSSL: cannot add a certificate extension: " + openssl_errors());
  }
  X509_EXTENSION_free(ext);
}

// A certificate for `subject_key` with CN=`common_name`, signed by `issuer_key` (self-signed
// when `issuer` is null).
Cert make_certificate(const std::string& common_name, EVP_PKEY& subject_key, X509* issuer,
                      EVP_PKEY& issuer_key, bool ca, const Validity& v) {
  Cert cert(X509_new());
  std::unique_ptr<BIGNUM, decltype(&BN_free)> serial(BN_new(), BN_free);
  std::time_t start = v.not_before != 0 ? v.not_before : std::time(nullptr);
  const bool ok =
      cert && serial && X509_set_version(cert.get(), 2) == 1 &&
      BN_rand(serial.get(), 159, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY) == 1 &&
      BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(cert.get())) != nullptr &&
      X509_time_adj_ex(X509_getm_notBefore(cert.get()), 0, 0, &start) != nullptr &&
      X509_time_adj_ex(X509_getm_notAfter(cert.get()), v.days, 0, &start) != nullptr &&
      X509_set_pubkey(cert.get(), &subject_key) == 1 &&
      X509_NAME_add_entry_by_txt(X509_get_subject_name(cert.get()), "CN", MBSTRING_UTF8,
                                 reinterpret_cast<const unsigned char*>(common_name.c_str()), -1,
                                 -1, 0) == 1 &&
      X509_set_issuer_name(cert.get(), issuer != nullptr ? X509_get_subject_name(issuer)
                                                         : X509_get_subject_name(cert.get())) == 1;
  if (!ok) throw std::runtime_error("OpenSSL: cannot build a certificate: " + openssl_errors());
  X509* signer = issuer != nullptr ? issuer : cert.get();
  add_extension(cert.get(), signer, NID_basic_constraints,
                ca ? "critical,CA:TRUE,pathlen:1" : "CA:FALSE");
  if (X509_sign(cert.get(), &issuer_key, EVP_sha256()) <= 0) {
    throw std::runtime_error("OpenSSL: cannot sign a certificate: " + openssl_errors());
  }
  return cert;
}

std::string governance_xml(int domain_id) {
  // sros2's default governance: authentication and access control required, everything
  // encrypted (discovery, liveliness, each topic's data and metadata), messages signed.
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_governance.xsd\">\n"
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      <domains>\n"
         "        <id>" +
         std::to_string(domain_id) +
         "</id>\n"
         "      </domains>\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

// `link` -> `target` (a relative path), replacing what is there.
void symlink_to(const fs::path& target, const fs::path& link) {
  std::error_code ec;
  fs::remove(link, ec);
  fs::create_symlink(target, link, ec);
  if (ec)
    throw ConfigError(link.string() + ": cannot link to " + target.string() + ": " + ec.message());
}

void make_dirs(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw ConfigError(dir.string() + ": cannot create the directory: " + ec.message());
}

struct Ca {
  Cert cert;
  Key key;
};

Ca read_ca(const std::string& keystore, const std::string& which) {
  return {read_certificate(keystore + "/public/" + which + "_ca.cert.pem"),
          read_private_key(keystore + "/private/" + which + "_ca.key.pem")};
}

void require_keystore(const std::string& keystore) {
  if (!is_keystore(keystore)) {
    throw ConfigError(keystore +
                      ": not a keystore (create one with `qavatar security "
                      "create-keystore " +
                      keystore + "`)");
  }
}

std::time_t asn1_time(const ASN1_TIME* t) {
  std::tm tm{};
  ASN1_TIME_to_tm(t, &tm);
  return timegm(&tm);
}

// Signs `grant` (its validity the certificate's) into the enclave's permissions files.
void write_permissions(const std::string& keystore, const std::string& dir, Grant grant) {
  const Cert cert = read_certificate(dir + "/cert.pem");
  grant.not_before = asn1_time(X509_get0_notBefore(cert.get()));
  grant.not_after = asn1_time(X509_get0_notAfter(cert.get()));
  const std::string xml = permissions_xml({grant});
  Ca ca = read_ca(keystore, "permissions");
  write_file(dir + "/permissions.xml", xml);
  write_file(dir + "/permissions.p7s", smime_sign(xml, *ca.cert, *ca.key));
}

}  // namespace

bool is_keystore(const std::string& dir) {
  for (const char* f : {"public/permissions_ca.cert.pem", "public/identity_ca.cert.pem",
                        "private/permissions_ca.key.pem", "private/identity_ca.key.pem",
                        "enclaves/governance.p7s"}) {
    if (!fs::is_regular_file(fs::path(dir) / f)) return false;
  }
  return true;
}

void check_enclave_name(const std::string& enclave) {
  auto bad = [&](const std::string& why) {
    throw ConfigError("enclave '" + enclave + "': " + why +
                      " (an enclave is / or /name[/name...], names of letters, digits and _ "
                      "not starting with a digit)");
  };
  if (enclave.empty() || enclave[0] != '/') bad("does not start with /");
  if (enclave == "/") return;
  if (enclave.back() == '/') bad("ends with /");
  size_t start = 1;
  while (start <= enclave.size()) {
    const size_t end = std::min(enclave.find('/', start), enclave.size());
    const std::string segment = enclave.substr(start, end - start);
    if (segment.empty()) bad("has an empty name between slashes");
    if (std::isdigit(static_cast<unsigned char>(segment[0]))) bad("a name starts with a digit");
    for (char c : segment)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') {
        bad(std::string("has the character '") + c + "'");
      }
    start = end + 1;
  }
}

std::string enclave_dir(const std::string& keystore, const std::string& enclave) {
  const std::string relative = enclave.size() > 1 ? enclave.substr(1) : "";
  return relative.empty() ? keystore + "/enclaves" : keystore + "/enclaves/" + relative;
}

void create_keystore(const std::string& dir, int domain_id, const Validity& validity) {
  if (is_keystore(dir)) throw ConfigError(dir + ": a keystore is there already");
  const fs::path root(dir);
  for (const char* sub : {"public", "private", "enclaves"}) make_dirs(root / sub);
  fs::permissions(root / "private", fs::perms::owner_all, fs::perm_options::replace);
  Key key = generate_key();
  const Cert cert = make_certificate(kCaName, *key, nullptr, *key, /*ca=*/true, validity);
  write_private_key(*key, (root / "private/ca.key.pem").string());
  write_certificate(*cert, (root / "public/ca.cert.pem").string());
  // One CA for identities and permissions, under both names (sros2's layout): a cell that
  // wants two CAs replaces a link with a file.
  for (const char* which : {"identity_ca", "permissions_ca"}) {
    symlink_to("ca.cert.pem", root / "public" / (std::string(which) + ".cert.pem"));
    symlink_to("ca.key.pem", root / "private" / (std::string(which) + ".key.pem"));
  }
  const std::string governance = governance_xml(domain_id);
  write_file((root / "enclaves/governance.xml").string(), governance);
  write_file((root / "enclaves/governance.p7s").string(), smime_sign(governance, *cert, *key));
}

void create_enclave(const std::string& keystore, const std::string& enclave, int domain_id,
                    const Validity& validity, bool renew) {
  require_keystore(keystore);
  check_enclave_name(enclave);
  const fs::path dir(enclave_dir(keystore, enclave));
  make_dirs(dir);
  // Links relative to the enclave, to the keystore's names (not what those link to), as sros2.
  const fs::path root = fs::absolute(keystore).lexically_normal();
  const fs::path here = fs::absolute(dir).lexically_normal();
  auto relative = [&](const fs::path& p) { return (root / p).lexically_relative(here); };
  for (const char* cert : {"identity_ca.cert.pem", "permissions_ca.cert.pem"}) {
    symlink_to(relative(fs::path("public") / cert), dir / cert);
  }
  if (here != root / "enclaves") {
    symlink_to(relative("enclaves/governance.p7s"), dir / "governance.p7s");
  }
  const bool have = fs::is_regular_file(dir / "cert.pem") && fs::is_regular_file(dir / "key.pem");
  if (!have || renew) {
    Ca ca = read_ca(keystore, "identity");
    Key key = generate_key();
    const Cert cert = make_certificate(enclave, *key, ca.cert.get(), *ca.key, false, validity);
    write_private_key(*key, (dir / "key.pem").string());
    write_certificate(*cert, (dir / "cert.pem").string());
  }
  Grant grant;
  if (fs::is_regular_file(dir / "permissions.xml")) {
    // Its rules kept, re-signed for the (new) certificate's validity.
    const std::string path = (dir / "permissions.xml").string();
    std::vector<Grant> grants = parse_permissions(read_file(path), path);
    if (grants.size() != 1) throw ConfigError(path + ": expected one <grant>");
    grant = grants.front();
  } else {
    grant.name = enclave;
    grant.subject_name = "CN=" + enclave;
    Rule all;  // sros2's default policy: every topic (and service and action), both ways
    all.domains = {{domain_id, domain_id}};
    all.publish = {"rq/*", "rr/*", "rt/*"};
    all.subscribe = all.publish;
    grant.rules = {all};
  }
  write_permissions(keystore, dir.string(), grant);
}

void create_permission(const std::string& keystore, const std::string& enclave,
                       const std::string& policy_file, int domain_id) {
  require_keystore(keystore);
  check_enclave_name(enclave);
  const std::string dir = enclave_dir(keystore, enclave);
  if (!fs::is_regular_file(dir + "/cert.pem")) {
    throw ConfigError("enclave " + enclave + ": " + dir +
                      "/cert.pem is missing (create the "
                      "enclave first: `qavatar security create-enclave " +
                      keystore + " " + enclave + "`)");
  }
  write_permissions(keystore, dir, grant_from_policy(policy_file, enclave, domain_id));
}

std::vector<std::string> list_enclaves(const std::string& keystore) {
  require_keystore(keystore);
  const fs::path enclaves = fs::path(keystore) / "enclaves";
  std::vector<std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(enclaves)) {
    if (entry.path().filename() != "key.pem") continue;
    const std::string rel = fs::relative(entry.path().parent_path(), enclaves).generic_string();
    out.push_back(rel == "." ? "/" : "/" + rel);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace qavatar_msgs::security
