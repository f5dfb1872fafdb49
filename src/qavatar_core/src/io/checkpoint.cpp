#include "qavatar_core/io/checkpoint.hpp"

#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace qavatar_core {

namespace {

constexpr char kMagic[8] = {'Q', 'A', 'V', 'C', 'K', 'P', 'T', '\n'};

}  // namespace

uint32_t crc32(const void* data, size_t bytes, uint32_t crc) {
  // crc32_z takes a size_t length (plain crc32 stops at 4 GiB, a large replay buffer's size).
  // zlib answers 0 for a null buffer whatever `crc` is: no bytes leave the CRC unchanged.
  if (bytes == 0) return crc;
  return static_cast<uint32_t>(::crc32_z(crc, static_cast<const Bytef*>(data), bytes));
}

CheckpointWriter::CheckpointWriter(std::string path) {
  file_.emplace(std::move(path));
  write(kMagic, sizeof(kMagic));
  const uint32_t version = kCheckpointFormatVersion;
  write(&version, sizeof(version));
}

CheckpointWriter::CheckpointWriter() {
  write(kMagic, sizeof(kMagic));
  const uint32_t version = kCheckpointFormatVersion;
  write(&version, sizeof(version));
}

void CheckpointWriter::put(const void* data, size_t bytes) {
  if (file_) {
    file_->write(data, bytes);
  } else {
    image_.append(static_cast<const char*>(data), bytes);
  }
}

void CheckpointWriter::write(const void* data, size_t bytes) {
  crc_ = crc32(data, bytes, crc_);
  length_ += bytes;
  put(data, bytes);
}

void CheckpointWriter::add_pieces(const std::string& name,
                                  const std::vector<std::pair<const void*, size_t>>& pieces) {
  if (name.empty()) throw std::invalid_argument("checkpoint section name must not be empty");
  const uint32_t name_len = static_cast<uint32_t>(name.size());
  write(&name_len, sizeof(name_len));
  write(name.data(), name.size());
  uint64_t size = 0;
  for (const auto& piece : pieces) size += piece.second;
  write(&size, sizeof(size));
  for (const auto& piece : pieces) {
    if (piece.second > 0) write(piece.first, piece.second);
  }
}

void CheckpointWriter::commit() {
  const uint32_t end = 0;
  write(&end, sizeof(end));
  const uint64_t length = length_;
  write(&length, sizeof(length));
  const uint32_t crc = crc_;
  put(&crc, sizeof(crc));  // not through write(): the CRC does not cover itself
  if (file_) file_->commit();
}

CheckpointReader::CheckpointReader(const std::string& path) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError("cannot open checkpoint " + path + ": " + std::strerror(errno));
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string bad = "checkpoint " + path + " is truncated or corrupt: ";
  constexpr size_t kTrailer = sizeof(uint64_t) + sizeof(uint32_t);
  constexpr size_t kMinimum = sizeof(kMagic) + sizeof(uint32_t) + sizeof(uint32_t) + kTrailer;
  if (data.size() < sizeof(kMagic) || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0) {
    throw CheckpointError("not a qavatar checkpoint (bad magic): " + path);
  }
  if (data.size() < kMinimum) {
    throw CheckpointError(bad + "only " + std::to_string(data.size()) + " bytes");
  }
  uint64_t length = 0;
  uint32_t stored_crc = 0;
  std::memcpy(&length, data.data() + data.size() - kTrailer, sizeof(length));
  std::memcpy(&stored_crc, data.data() + data.size() - sizeof(uint32_t), sizeof(stored_crc));
  if (length != data.size() - kTrailer) {
    throw CheckpointError(bad + "the trailer records " + std::to_string(length + kTrailer) +
                          " bytes but the file has " + std::to_string(data.size()));
  }
  const uint32_t crc = crc32(data.data(), data.size() - sizeof(uint32_t));
  if (crc != stored_crc) {
    char text[96];
    std::snprintf(text, sizeof(text), "CRC-32 mismatch (stored %08x, computed %08x)", stored_crc,
                  crc);
    throw CheckpointError(bad + text);
  }
  uint32_t format_version = 0;
  std::memcpy(&format_version, data.data() + sizeof(kMagic), sizeof(format_version));
  if (format_version != kCheckpointFormatVersion) {
    throw CheckpointError("checkpoint " + path + " has format version " +
                          std::to_string(format_version) + ", this build reads version " +
                          std::to_string(kCheckpointFormatVersion));
  }
  size_t pos = sizeof(kMagic) + sizeof(uint32_t);
  const size_t body_end = data.size() - kTrailer;
  // (n > body_end - pos, not pos + n > body_end: a size near 2^64 would wrap the sum and send
  // the parser back into the file, found by fuzz_checkpoint)
  auto need = [&](uint64_t n) {
    if (n > body_end - pos) throw CheckpointError(bad + "a section runs past the end");
  };
  while (true) {
    need(sizeof(uint32_t));
    uint32_t name_len = 0;
    std::memcpy(&name_len, data.data() + pos, sizeof(name_len));
    pos += sizeof(name_len);
    if (name_len == 0) break;
    need(uint64_t{name_len} + sizeof(uint64_t));
    std::string name = data.substr(pos, name_len);
    pos += name_len;
    uint64_t size = 0;
    std::memcpy(&size, data.data() + pos, sizeof(size));
    pos += sizeof(size);
    need(size);
    sections_[name] = data.substr(pos, size);
    pos += size;
  }
  if (pos != body_end) throw CheckpointError(bad + "bytes after the last section");
}

const std::string& CheckpointReader::section(const std::string& name) const {
  auto it = sections_.find(name);
  if (it == sections_.end())
    throw CheckpointError("checkpoint " + path_ + " has no section '" + name + "'");
  return it->second;
}

void ByteReader::get_bytes(void* out, size_t n) {
  if (pos_ + n > bytes_.size()) {
    throw CheckpointError("checkpoint section '" + what_ + "' is shorter than its contents need");
  }
  std::memcpy(out, bytes_.data() + pos_, n);
  pos_ += n;
}

std::string ByteReader::get_string() {
  const auto n = get<uint64_t>();
  if (n > remaining())
    throw CheckpointError("checkpoint section '" + what_ + "' has a bad string length");
  std::string s = bytes_.substr(pos_, n);
  pos_ += n;
  return s;
}

std::string format_manifest(const Manifest& manifest) {
  std::ostringstream out;
  for (const auto& [key, value] : manifest) out << key << ": " << value << "\n";
  return out.str();
}

Manifest parse_manifest(const std::string& text) {
  Manifest manifest;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const size_t colon = line.find(": ");
    if (colon == std::string::npos) continue;
    manifest[line.substr(0, colon)] = line.substr(colon + 2);
  }
  return manifest;
}

Manifest read_checkpoint_manifest(const std::string& path) {
  CheckpointReader reader(path);
  return parse_manifest(reader.section("manifest"));
}

}  // namespace qavatar_core
