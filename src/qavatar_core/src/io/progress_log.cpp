#include "qavatar_core/io/progress_log.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include "qavatar_msgs/errors.hpp"

namespace qavatar_core {

ProgressLog::ProgressLog(std::string path, std::vector<std::string> columns,
                         int64_t resume_at_steps)
    : path_(std::move(path)), columns_(std::move(columns)) {
  std::string header;
  for (size_t i = 0; i < columns_.size(); ++i) header += (i ? "," : "") + columns_[i];
  std::string kept = header + "\n";
  if (resume_at_steps >= 0) {
    std::ifstream in(path_, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Only lines ending in '\n' are whole: a crash while appending can tear the last one.
    size_t start = 0;
    bool first = true;
    for (size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
      const std::string line = text.substr(start, end - start);
      if (first) {
        first = false;
        if (line != header) {
          throw qavatar_msgs::ConfigError(
              path_ + ": columns differ from this run's (file: " + line + "; run: " + header + ")");
        }
        continue;
      }
      if (line.empty()) continue;
      const double steps = std::strtod(line.c_str(), nullptr);
      if (steps <= static_cast<double>(resume_at_steps)) kept += line + "\n";
    }
  }
  write_file_atomically(path_, kept);
  out_.emplace(path_);
}

void ProgressLog::write(const std::map<std::string, double>& row) {
  std::ostringstream line;
  line.precision(10);
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i) line << ',';
    auto it = row.find(columns_[i]);
    if (it != row.end() && std::isfinite(it->second)) line << it->second;
  }
  line << '\n';
  out_->append(line.str());  // one record: a crash can tear only this last line
}

}  // namespace qavatar_core
