#include "qavatar_msgs/security/enclave.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "openssl.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/security/keystore.hpp"

namespace qavatar_msgs::security {
namespace fs = std::filesystem;
using namespace detail;

namespace {

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? v : "";
}

std::string subject_of(X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

std::string time_text(const ASN1_TIME* t) {
  Bio out(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(out.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

// Verifies `cert` against the CA `ca` at `now`; the reason in words when it does not verify.
std::string verify_against(X509* cert, X509* ca, std::time_t now, const std::string& ca_file) {
  Store store(X509_STORE_new());
  StoreCtx ctx(X509_STORE_CTX_new());
  if (!store || !ctx || X509_STORE_add_cert(store.get(), ca) != 1 ||
      X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr) != 1) {
    throw std::runtime_error("OpenSSL: " + openssl_errors());
  }
  X509_STORE_CTX_set_time(ctx.get(), 0, now);
  if (X509_verify_cert(ctx.get()) == 1) return "";
  const int err = X509_STORE_CTX_get_error(ctx.get());
  X509* bad = X509_STORE_CTX_get_current_cert(ctx.get());
  const std::string which = bad == ca ? "the CA certificate " + ca_file : "the certificate";
  ERR_clear_error();
  switch (err) {
    case X509_V_ERR_CERT_HAS_EXPIRED:
      return which + " expired on " + time_text(X509_get0_notAfter(bad ? bad : cert));
    case X509_V_ERR_CERT_NOT_YET_VALID:
      return which + " is not valid before " + time_text(X509_get0_notBefore(bad ? bad : cert));
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT:
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY:
    case X509_V_ERR_DEPTH_ZERO_SELF_SIGNED_CERT:
    case X509_V_ERR_SELF_SIGNED_CERT_IN_CHAIN:
      return "it is not signed by the CA of " + ca_file + " (its issuer is another CA)";
    case X509_V_ERR_CERT_SIGNATURE_FAILURE:
      return "it is not signed by the CA of " + ca_file +
             " (signature mismatch: another CA of the same name, or the certificate was altered)";
    default:
      return X509_verify_cert_error_string(err);
  }
}

// The content of an S/MIME document signed by the CA `ca`, or the reason it is refused.
std::string verified_content(const std::string& file, X509* ca, std::time_t now,
                             const std::string& ca_file, const std::string& enclave) {
  const std::string bytes = read_file(file);
  Bio in(BIO_new_mem_buf(bytes.data(), static_cast<int>(bytes.size())));
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  auto refuse = [&](const std::string& why) {
    return ConfigError("enclave " + enclave + ": " + file + " is refused: " + why);
  };
  if (!p7) throw refuse("not an S/MIME signed document (" + openssl_errors() + ")");
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), now);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    const unsigned long e = ERR_peek_last_error();
    const std::string detail = openssl_errors();
    if (ERR_GET_REASON(e) == PKCS7_R_CERTIFICATE_VERIFY_ERROR) {
      throw refuse("it is not signed by the permissions CA of " + ca_file + " (" + detail + ")");
    }
    throw refuse(
        "signature mismatch: the document was altered after it was signed, or signed "
        "by another key (" +
        detail + ")");
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

}  // namespace

SecurityConfig SecurityConfig::from_environment(const std::string& enclave_argument) {
  SecurityConfig c;
  c.enabled = env("ROS_SECURITY_ENABLE") == "true";  // ROS 2: exactly "true"
  const std::string strategy = env("ROS_SECURITY_STRATEGY");
  if (!strategy.empty() && strategy != "Enforce" && strategy != "Permissive") {
    throw ConfigError("ROS_SECURITY_STRATEGY '" + strategy + "' is neither Enforce nor Permissive");
  }
  c.enforce = strategy == "Enforce";
  c.keystore = env("ROS_SECURITY_KEYSTORE");
  const std::string override_enclave = env("ROS_SECURITY_ENCLAVE_OVERRIDE");
  c.enclave = !override_enclave.empty()   ? override_enclave
              : !enclave_argument.empty() ? enclave_argument
                                          : "/";
  if (c.enabled) check_enclave_name(c.enclave);
  return c;
}

EnclaveFiles EnclaveFiles::in(const std::string& keystore, const std::string& enclave) {
  EnclaveFiles f;
  f.dir = enclave_dir(keystore, enclave);
  f.identity_ca = f.dir + "/identity_ca.cert.pem";
  f.cert = f.dir + "/cert.pem";
  f.key = f.dir + "/key.pem";
  f.permissions_ca = f.dir + "/permissions_ca.cert.pem";
  f.governance = f.dir + "/governance.p7s";
  f.permissions = f.dir + "/permissions.p7s";
  return f;
}

Grant check_enclave(const EnclaveFiles& f, const std::string& enclave, int domain_id,
                    std::time_t now) {
  const std::string where = "enclave " + enclave + ": ";
  for (const std::string* file :
       {&f.identity_ca, &f.cert, &f.key, &f.permissions_ca, &f.governance, &f.permissions}) {
    if (!fs::exists(*file)) {
      throw ConfigError(where + *file +
                        " is missing (make the enclave with `qavatar security "
                        "create-enclave KEYSTORE " +
                        enclave + "`)");
    }
  }
  auto named = [&](auto&& read, const std::string& file) {
    try {
      return read(file);
    } catch (const ConfigError& e) {
      throw ConfigError(where + e.what());
    }
  };
  const Cert identity_ca = named(read_certificate, f.identity_ca);
  const Cert cert = named(read_certificate, f.cert);
  const Key key = named(read_private_key, f.key);
  const Cert permissions_ca = named(read_certificate, f.permissions_ca);
  const std::string why = verify_against(cert.get(), identity_ca.get(), now, f.identity_ca);
  if (!why.empty()) throw ConfigError(where + f.cert + " is refused: " + why);
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    throw ConfigError(where + f.key + " is not the private key of " + f.cert);
  }
  (void)verified_content(f.governance, permissions_ca.get(), now, f.permissions_ca, enclave);
  const std::string permissions =
      verified_content(f.permissions, permissions_ca.get(), now, f.permissions_ca, enclave);
  const std::string subject = subject_of(cert.get());
  for (const Grant& g : parse_permissions(permissions, f.permissions)) {
    if (g.subject_name != subject) continue;
    if (now < g.not_before || now > g.not_after) {
      throw ConfigError(where + f.permissions + " is refused: its grant for " + subject +
                        " is valid from " + iso_utc(g.not_before) + " to " + iso_utc(g.not_after) +
                        " UTC, not now");
    }
    const bool on_domain = std::any_of(g.rules.begin(), g.rules.end(), [&](const Rule& r) {
      return std::any_of(r.domains.begin(), r.domains.end(), [&](const auto& d) {
        return domain_id >= d.first && domain_id <= d.second;
      });
    });
    if (!on_domain && !g.default_allow) {
      throw ConfigError(where + f.permissions + " grants " + subject + " nothing on domain " +
                        std::to_string(domain_id) + " (made for another ROS_DOMAIN_ID?)");
    }
    return g;
  }
  throw ConfigError(where + f.permissions + " has no grant for the certificate's subject " +
                    subject);
}

std::vector<std::pair<std::string, std::string>> participant_properties(const EnclaveFiles& f) {
  auto file = [](const std::string& path) { return "file://" + fs::absolute(path).string(); };
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", file(f.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", file(f.cert)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", file(f.key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", file(f.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", file(f.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", file(f.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace qavatar_msgs::security
