#pragma once

// What crosses the wire and how it is checked: a strict CDR decoder that never throws, the
// layout hash every endpoint announces, and the type support the runtime registers (typed on
// the writer side, raw bytes on the reader side, so that decoding happens in our code where
// every failure is caught and counted).
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/BadParamException.h>
#include <fastcdr/exceptions/NotEnoughMemoryException.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "qavatar_msgs/type_support.hpp"

namespace qavatar_msgs {

// Why a payload was not accepted as a T (kOk: it was).
enum class DecodeStatus {
  kOk,
  kTooShort,          // fewer bytes than the 4-byte encapsulation header
  kBadEncapsulation,  // not plain CDR (big or little endian, options 0)
  kTruncated,         // the payload ends inside a field (or a sequence claims more than is left)
  kTrailingBytes,     // bytes left after the last field (a longer layout under our type name)
  kDecoderException,  // any other exception from the generated decoder
};
const char* decode_status_name(DecodeStatus s);

// Decodes `size` bytes (encapsulation header included, exactly as on the wire) into `*msg`.
// Never throws; on failure `*msg` is unspecified. Up to 3 trailing zero bytes are accepted as
// alignment padding (RTPS allows a writer to pad the payload to 4 bytes).
template <typename T>
DecodeStatus decode(const uint8_t* data, size_t size, T* msg) {
  if (size < 4) return DecodeStatus::kTooShort;
  // Encapsulation kinds 0 (CDR_BE) and 1 (CDR_LE), options 0; anything else (parameter lists,
  // XCDR2, garbage) is not what our writers send.
  if (data[0] != 0 || data[1] > 1 || data[2] != 0 || data[3] != 0) {
    return DecodeStatus::kBadEncapsulation;
  }
  try {
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<uint8_t*>(data)), size);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.read_encapsulation();
    msg->deserialize(cdr);
    const size_t used = cdr.getSerializedDataLength();
    if (used > size) return DecodeStatus::kTruncated;
    if (size - used > 3) return DecodeStatus::kTrailingBytes;
    for (size_t i = used; i < size; ++i) {
      if (data[i] != 0) return DecodeStatus::kTrailingBytes;
    }
    return DecodeStatus::kOk;
  } catch (const eprosima::fastcdr::exception::NotEnoughMemoryException&) {
    return DecodeStatus::kTruncated;
  } catch (const eprosima::fastcdr::exception::BadParamException&) {
    return DecodeStatus::kBadEncapsulation;
  } catch (...) {
    // std::bad_alloc, std::length_error or anything else a decoder may throw: the sample is
    // rejected, the process goes on.
    return DecodeStatus::kDecoderException;
  }
}

// "qavatar_typehash=<hex>;" — carried in every endpoint's USER_DATA (as ROS 2 carries its
// RIHS01 hash). The hash (build-time, SHA-256 prefix) covers the IDL of the type and of the
// types it includes, with comments and whitespace removed, so any change of layout changes it.
std::string type_hash_user_data(const char* type_hash);
// The hash announced in a USER_DATA value ("" when there is none).
std::string type_hash_from_user_data(const std::vector<uint8_t>& user_data);

namespace detail {

// A sample as the reader takes it: the serialized payload, decoded later by decode<T>().
struct RawSample {
  std::vector<uint8_t> bytes;
};

// Type support registered with the participant. serialize() takes a T* (our writers);
// deserialize() copies the payload into a RawSample (our readers) and never throws.
template <typename T>
class WireType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  WireType() {
    setName(TypeSupportOf<T>::kName);
    m_typeSize = typed_.m_typeSize;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    return typed_.serialize(data, payload);
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto* raw = static_cast<RawSample*>(data);
    raw->bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return typed_.getSerializedSizeProvider(data);
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }

 private:
  typename TypeSupportOf<T>::PubSubType typed_;
};

}  // namespace detail
}  // namespace qavatar_msgs
