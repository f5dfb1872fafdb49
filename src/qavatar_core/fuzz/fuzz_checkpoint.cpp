// libFuzzer target: the checkpoint reader and what is decoded from a checkpoint without
// LibTorch (the manifest, the replay buffer's sections). The input is a checkpoint body; the
// target closes it with a valid length and CRC-32 half of the time, so the fuzzer reaches the
// section parser instead of stopping at the checksum. Bad input must end in CheckpointError
// (or std::invalid_argument for a buffer of impossible sizes), never in a crash, a leak, UB or
// an allocation the file cannot justify.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "qavatar_core/io/checkpoint.hpp"
#include "qavatar_core/rl/replay_buffer.hpp"

namespace qc = qavatar_core;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/qavatar_fuzz_ckpt_" + std::to_string(getpid());
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (size > 0 && (data[0] & 1)) {
    // Seal as CheckpointWriter does: u64 length of the body, then u32 CRC of all before it.
    const uint64_t length = bytes.size();
    bytes.append(reinterpret_cast<const char*>(&length), sizeof(length));
    const uint32_t crc = qc::crc32(bytes.data(), bytes.size());
    bytes.append(reinterpret_cast<const char*>(&crc), sizeof(crc));
  }
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  }
  try {
    const qc::CheckpointReader reader(path);
    if (reader.has("manifest")) (void)qc::parse_manifest(reader.section("manifest"));
    if (reader.has("replay.meta")) {
      qc::ReplayBuffer buffer(1000, 3, 2);
      buffer.read_sections(reader);
    }
  } catch (const qc::CheckpointError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
