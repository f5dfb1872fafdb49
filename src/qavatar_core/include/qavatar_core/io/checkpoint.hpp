#pragma once

// The checkpoint container: named binary sections in one file, written atomically (through
// AtomicFile: temp file in the same directory, fsync, rename, fsync of the directory) and
// closed by a length and a CRC-32 (zlib's) over everything before it, so a truncated or
// corrupted file is always detected and an interrupted write never replaces the previous
// checkpoint.
//
// Layout (little-endian):
//   "QAVCKPT\n"  u32 format_version
//   { u32 name_len > 0, name, u64 size, size bytes }*   u32 0
//   u64 length of everything before this field    u32 crc32 of everything before this field
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "qavatar_core/io/atomic_file.hpp"

namespace qavatar_core {

constexpr uint32_t kCheckpointFormatVersion = 1;

// A checkpoint file that cannot be read: missing, truncated, corrupt, or lacking a section.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The CRC-32 of zip and PNG (zlib's crc32); `crc` continues an earlier value.
uint32_t crc32(const void* data, size_t bytes, uint32_t crc = 0);

class CheckpointWriter {
 public:
  // Opens `<path>.tmp.<pid>` next to `path`; nothing at `path` changes until commit(), and
  // destroying the writer without commit() removes the temp file.
  explicit CheckpointWriter(std::string path);
  // In memory: the same bytes go to image() instead of a file, so that a checkpoint can be
  // taken now and written later, off the thread that took it (write_file_atomically).
  CheckpointWriter();

  void add(const std::string& name, const std::string& bytes) {
    add_pieces(name, {{bytes.data(), bytes.size()}});
  }
  // A section given as several pieces (avoids copying large arrays into one buffer).
  void add_pieces(const std::string& name,
                  const std::vector<std::pair<const void*, size_t>>& pieces);
  // Writes the trailer, fsyncs, renames over `path`, fsyncs the directory (in memory: the
  // trailer only).
  void commit();
  // The whole file after commit() of an in-memory writer.
  const std::string& image() const { return image_; }

 private:
  void write(const void* data, size_t bytes);
  void put(const void* data, size_t bytes);
  std::optional<AtomicFile> file_;
  std::string image_;
  uint64_t length_ = 0;
  uint32_t crc_ = 0;
};

class CheckpointReader {
 public:
  // Reads and verifies the whole file; throws CheckpointError naming the file and the problem.
  explicit CheckpointReader(const std::string& path);

  bool has(const std::string& name) const { return sections_.count(name) > 0; }
  // Throws CheckpointError when the section is missing.
  const std::string& section(const std::string& name) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::map<std::string, std::string> sections_;
};

// Little-endian-on-this-host binary encoding of a section's fields.
class ByteWriter {
 public:
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void put_bytes(const void* data, size_t n) { bytes_.append(static_cast<const char*>(data), n); }
  void put_string(const std::string& s) {
    put<uint64_t>(s.size());
    bytes_.append(s);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  // `what` names the section in error messages.
  ByteReader(const std::string& bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}
  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    get_bytes(&value, sizeof(T));
    return value;
  }
  void get_bytes(void* out, size_t n);
  std::string get_string();
  size_t remaining() const { return bytes_.size() - pos_; }

 private:
  const std::string& bytes_;
  std::string what_;
  size_t pos_ = 0;
};

// A manifest section: "key: value" lines, human-readable with `strings`.
using Manifest = std::map<std::string, std::string>;
std::string format_manifest(const Manifest& manifest);
Manifest parse_manifest(const std::string& text);
// Reads the "manifest" section of a checkpoint (verifying the whole file first).
Manifest read_checkpoint_manifest(const std::string& path);

}  // namespace qavatar_core
