#pragma once

// OpenSSL objects owned by unique_ptr, and the few calls every security file uses. Private to
// the security sources: nothing cryptographic is written here, only OpenSSL called.
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <memory>
#include <string>

#include "files.hpp"

namespace qavatar_msgs::security::detail {

struct BioFree {
  void operator()(BIO* b) const { BIO_free_all(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};
struct StoreCtxFree {
  void operator()(X509_STORE_CTX* c) const { X509_STORE_CTX_free(c); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
using Cert = std::unique_ptr<X509, X509Free>;
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Pkcs7 = std::unique_ptr<PKCS7, Pkcs7Free>;
using Store = std::unique_ptr<X509_STORE, StoreFree>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, StoreCtxFree>;

// OpenSSL's queued errors as one line (and the queue cleared), or `fallback` when none.
std::string openssl_errors(const std::string& fallback = "unknown OpenSSL error");

// PEM files. Each throws ConfigError naming `path` and what is wrong with it.
Cert read_certificate(const std::string& path);
Key read_private_key(const std::string& path);
void write_certificate(const X509& cert, const std::string& path);
// Written with mode 0600 (created so: never readable by others, not even for a moment).
void write_private_key(const EVP_PKEY& key, const std::string& path);

// The S/MIME document (PKCS#7, detached, text/plain) of `content` signed by `cert`/`key`, as
// sros2 and the DDS-Security specification's governance and permissions files are.
std::string smime_sign(const std::string& content, const X509& cert, EVP_PKEY& key);

}  // namespace qavatar_msgs::security::detail
