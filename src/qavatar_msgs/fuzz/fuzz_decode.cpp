// libFuzzer target: the strict decoder of every message type (what every subscription runs on
// a peer's bytes). The first byte picks the type, the rest is the payload. decode() must never
// throw, crash or read out of bounds (ASan/UBSan), and what it accepts must re-encode.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/serialization.hpp"
#include "qavatar_msgs/wire.hpp"

namespace qm = qavatar_msgs;

namespace {

template <typename T>
void check(const uint8_t* data, size_t size) {
  T msg;
  if (qm::decode(data, size, &msg) != qm::DecodeStatus::kOk) return;
  T again;
  const auto bytes = qm::serialize(msg);
  if (qm::decode(bytes.data(), bytes.size(), &again) != qm::DecodeStatus::kOk) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t* payload = data + 1;
  const size_t n = size - 1;
  switch (data[0] % 8) {
    case 0:
      check<qm::msg::Time>(payload, n);
      break;
    case 1:
      check<qm::msg::RobotState>(payload, n);
      break;
    case 2:
      check<qm::msg::Observation>(payload, n);
      break;
    case 3:
      check<qm::msg::Action>(payload, n);
      break;
    case 4:
      check<qm::msg::Transition>(payload, n);
      break;
    case 5:
      check<qm::msg::EpisodeSummary>(payload, n);
      break;
    case 6:
      check<qm::msg::PolicyWeights>(payload, n);
      break;
    default:
      check<qm::msg::TrainingStatus>(payload, n);
      break;
  }
  return 0;
}
