#include "qavatar_core/io/progress_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "qavatar_msgs/errors.hpp"

namespace qavatar_core {

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

std::string dir_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string temp = path + ".tmp." + std::to_string(getpid());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + temp + ": " + std::strerror(errno));
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      ::unlink(temp.c_str());
      throw std::runtime_error("cannot write " + temp + ": " + std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0 || std::rename(temp.c_str(), path.c_str()) != 0) {
    ::unlink(temp.c_str());
    throw std::runtime_error("cannot replace " + path + ": " + std::strerror(errno));
  }
  const int dir = ::open(dir_of(path).c_str(), O_RDONLY | O_DIRECTORY);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

ProgressLog::ProgressLog(std::string path, std::vector<std::string> columns,
                         int64_t resume_at_steps)
    : path_(std::move(path)), columns_(std::move(columns)) {
  const std::string header = join(columns_);
  std::string kept = header + "\n";
  if (resume_at_steps >= 0) {
    std::ifstream in(path_);
    std::string line;
    if (in && std::getline(in, line)) {
      if (line != header) {
        throw qavatar_msgs::ConfigError(path_ + ": columns differ from this run's (file: " + line +
                                        "; run: " + header + ")");
      }
      while (std::getline(in, line)) {
        if (line.empty()) continue;
        const double steps = std::strtod(line.c_str(), nullptr);
        if (steps <= static_cast<double>(resume_at_steps)) kept += line + "\n";
      }
    }
  }
  write_file_atomically(path_, kept);
  out_.open(path_, std::ios::app);
  if (!out_) throw std::runtime_error("cannot append to " + path_);
}

void ProgressLog::write(const std::map<std::string, double>& row) {
  std::ostringstream line;
  line.precision(10);
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i) line << ',';
    auto it = row.find(columns_[i]);
    if (it != row.end() && std::isfinite(it->second)) line << it->second;
  }
  out_ << line.str() << '\n';
  out_.flush();
}

}  // namespace qavatar_core
