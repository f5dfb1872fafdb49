#include "openssl.hpp"

#include "qavatar_msgs/errors.hpp"

namespace qavatar_msgs::security::detail {

std::string openssl_errors(const std::string& fallback) {
  std::string text;
  for (unsigned long e = ERR_get_error(); e != 0; e = ERR_get_error()) {
    char line[256];
    ERR_error_string_n(e, line, sizeof line);
    if (!text.empty()) text += "; ";
    text += line;
  }
  return text.empty() ? fallback : text;
}

namespace {

Bio memory_bio(const std::string& bytes) {
  Bio bio(BIO_new_mem_buf(bytes.data(), static_cast<int>(bytes.size())));
  if (!bio) throw std::runtime_error("OpenSSL: " + openssl_errors());
  return bio;
}

std::string bio_text(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<size_t>(n));
}

}  // namespace

Cert read_certificate(const std::string& path) {
  const std::string pem = read_file(path);
  Bio bio = memory_bio(pem);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) {
    throw ConfigError(path + ": not a PEM X.509 certificate (" + openssl_errors() + ")");
  }
  return cert;
}

Key read_private_key(const std::string& path) {
  const std::string pem = read_file(path);
  Bio bio = memory_bio(pem);
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) throw ConfigError(path + ": not a PEM private key (" + openssl_errors() + ")");
  return key;
}

void write_certificate(const X509& cert, const std::string& path) {
  Bio out(BIO_new(BIO_s_mem()));
  if (!out || PEM_write_bio_X509(out.get(), const_cast<X509*>(&cert)) != 1) {
    throw std::runtime_error("OpenSSL: cannot encode a certificate: " + openssl_errors());
  }
  write_file(path, bio_text(out.get()));
}

void write_private_key(const EVP_PKEY& key, const std::string& path) {
  Bio out(BIO_new(BIO_s_mem()));
  // PKCS#8, unencrypted, as sros2 writes it (the DDS-Security plugins read it without a password).
  if (!out || PEM_write_bio_PrivateKey(out.get(), const_cast<EVP_PKEY*>(&key), nullptr, nullptr, 0,
                                       nullptr, nullptr) != 1) {
    throw std::runtime_error("OpenSSL: cannot encode a private key: " + openssl_errors());
  }
  write_file(path, bio_text(out.get()), 0600);
}

std::string smime_sign(const std::string& content, const X509& cert, EVP_PKEY& key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT;
  Bio in = memory_bio(content);
  Pkcs7 p7(PKCS7_sign(const_cast<X509*>(&cert), &key, nullptr, in.get(), flags));
  if (!p7) throw std::runtime_error("OpenSSL: cannot sign: " + openssl_errors());
  Bio again = memory_bio(content);  // PKCS7_sign has read the first one to its end
  Bio out(BIO_new(BIO_s_mem()));
  if (!out || SMIME_write_PKCS7(out.get(), p7.get(), again.get(), flags) != 1) {
    throw std::runtime_error("OpenSSL: cannot write S/MIME: " + openssl_errors());
  }
  return bio_text(out.get());
}

}  // namespace qavatar_msgs::security::detail
