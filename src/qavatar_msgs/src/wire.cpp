#include "qavatar_msgs/wire.hpp"

namespace qavatar_msgs {

namespace {
const char kHashKey[] = "qavatar_typehash=";
}

const char* decode_status_name(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kTooShort:
      return "shorter than the encapsulation header";
    case DecodeStatus::kBadEncapsulation:
      return "invalid CDR encapsulation header";
    case DecodeStatus::kTruncated:
      return "truncated (ends inside a field)";
    case DecodeStatus::kTrailingBytes:
      return "trailing bytes after the last field";
    case DecodeStatus::kDecoderException:
      return "decoder exception";
  }
  return "unknown";
}

std::string type_hash_user_data(const char* type_hash) {
  return std::string(kHashKey) + type_hash + ";";
}

std::string type_hash_from_user_data(const std::vector<uint8_t>& user_data) {
  const std::string text(user_data.begin(), user_data.end());
  const size_t start = text.find(kHashKey);
  if (start == std::string::npos) return "";
  const size_t value = start + sizeof(kHashKey) - 1;
  const size_t end = text.find(';', value);
  return text.substr(value, end == std::string::npos ? std::string::npos : end - value);
}

}  // namespace qavatar_msgs
