// libFuzzer target: what a policy node does with a peer's PolicyWeights sample, past the CDR
// decoder (fuzz_decode covers that): from_message's semantic decoding (layer sizes, value
// counts, finiteness) and the Eigen actor built from what it accepts. The input is the sample as
// it travels on the wire (encapsulation header, then CDR). Bad input must end in
// std::invalid_argument, never in a crash, UB, a read out of bounds or an allocation the
// sample cannot justify; what is accepted must build an actor that answers an observation.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "policy_weights.hpp"
#include "qavatar_core/inference/eigen_actor.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/wire.hpp"

namespace qc = qavatar_core;
namespace qm = qavatar_msgs;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  qm::msg::PolicyWeights m;
  if (qm::decode(data, size, &m) != qm::DecodeStatus::kOk) return 0;
  // The real architecture string half of the time, so that the fuzzer gets past that check.
  if (size > 0 && (data[size - 1] & 1)) m.architecture(qc::kActorArchitecture);
  try {
    qc::EigenActor actor(qc::from_message(m));
    std::vector<float> obs(static_cast<size_t>(actor.obs_dim()), 0.5f);
    std::vector<float> action(static_cast<size_t>(actor.act_dim()));
    actor.deterministic(obs.data(), action.data());  // (finite weights may still overflow
                                                     // to NaN: the sim refuses such actions)
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
