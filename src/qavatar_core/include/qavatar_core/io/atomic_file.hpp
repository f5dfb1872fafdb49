#pragma once

// The one way qavatar replaces a file, and the one way it appends to one.
//
// Replacing (AtomicFile, write_file_atomically): the content goes to `<path>.tmp.<pid>` in the
// same directory, is fsynced, renamed over `path`, and then the directory is fsynced. A rename
// within one file system is atomic, so a reader, or a process restarted after a crash or a
// power cut, finds the old file or the new one, never a mix. If the write is abandoned (an
// exception, the object destroyed before commit()), the temp file is removed and `path` is
// untouched; after a hard kill at worst a stale `.tmp.<pid>` file is left beside it.
//
// Appending (AppendFile): each record is written whole (retrying short writes) through an
// O_APPEND descriptor, so once append() returns the record is in the kernel and survives the
// process dying. A crash *during* append() can leave only the last record torn, and a torn
// record lacks its final '\n' (records are lines, written first byte to last). So a reader of
// an appended file drops a last line that does not end in '\n'; ProgressLog does this when it
// reopens a log to resume, and rewrites the kept lines with write_file_atomically.
//
// Header-only (POSIX and <filesystem>), so code that does not link LibTorch can use it too.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace qavatar_core {

namespace atomic_file_detail {

inline std::runtime_error errno_error(const std::string& what, const std::string& path) {
  return std::runtime_error(what + " " + path + ": " + std::strerror(errno));
}

// Writes all `bytes` to `fd`, continuing after short writes and signals.
inline void write_all(int fd, const void* data, size_t bytes, const std::string& path) {
  const char* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::write(fd, p, bytes);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw errno_error("cannot write", path);
    }
    p += n;
    bytes -= static_cast<size_t>(n);
  }
}

}  // namespace atomic_file_detail

// A file written in pieces that replaces `path` only on commit(). Errors: std::runtime_error
// naming the file and the system's reason.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path)
      : path_(std::move(path)), temp_path_(path_ + ".tmp." + std::to_string(::getpid())) {
    fd_ = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) throw atomic_file_detail::errno_error("cannot create", temp_path_);
  }
  ~AtomicFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) {
      std::error_code ignored;
      std::filesystem::remove(temp_path_, ignored);
    }
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, size_t bytes) {
    if (fd_ < 0) throw std::logic_error("AtomicFile: write after commit to " + path_);
    atomic_file_detail::write_all(fd_, data, bytes, temp_path_);
  }

  // fsync, rename over `path`, fsync of the directory (which makes the rename durable).
  void commit() {
    if (fd_ < 0) throw std::logic_error("AtomicFile: second commit of " + path_);
    const int fd = fd_;
    fd_ = -1;
    const bool synced = ::fsync(fd) == 0;
    const int sync_errno = errno;
    if (::close(fd) != 0 || !synced) {
      if (!synced) errno = sync_errno;
      throw atomic_file_detail::errno_error("cannot flush", temp_path_);
    }
    std::error_code ec;
    std::filesystem::rename(temp_path_, path_, ec);
    if (ec)
      throw std::runtime_error("cannot rename " + temp_path_ + " to " + path_ + ": " +
                               ec.message());
    committed_ = true;
    std::filesystem::path dir = std::filesystem::path(path_).parent_path();
    if (dir.empty()) dir = ".";
    // Best effort: a few file systems refuse fsync on a directory; the data is safe already.
    const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir_fd >= 0) {
      ::fsync(dir_fd);
      ::close(dir_fd);
    }
  }

 private:
  std::string path_;
  std::string temp_path_;
  int fd_ = -1;
  bool committed_ = false;
};

// Replaces `path` with `content` atomically (see the top of this file).
inline void write_file_atomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  file.write(content.data(), content.size());
  file.commit();
}

// A file that records are appended to (created when missing), see the top of this file.
class AppendFile {
 public:
  explicit AppendFile(std::string path) : path_(std::move(path)) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw atomic_file_detail::errno_error("cannot append to", path_);
  }
  ~AppendFile() { ::close(fd_); }
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  // One whole record; a line must end in '\n' (its last byte is written last).
  void append(const std::string& record) {
    atomic_file_detail::write_all(fd_, record.data(), record.size(), path_);
  }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace qavatar_core
