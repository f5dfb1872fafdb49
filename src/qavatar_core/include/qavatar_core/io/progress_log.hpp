#pragma once

// progress.csv: one row per log interval, columns fixed when the log is opened, SB3-like keys
// ("time/total_timesteps", "eval/mean_reward", ...). No LibTorch.
#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace qavatar_core {

class ProgressLog {
 public:
  // Creates `path` with a header row. With resume_at_steps >= 0 an existing log is kept up
  // to and including the rows whose first column is <= resume_at_steps (rows written after
  // the checkpoint being resumed are dropped, so the curve has no duplicates); its header must
  // equal `columns` (else ConfigError naming both).
  ProgressLog(std::string path, std::vector<std::string> columns, int64_t resume_at_steps = -1);

  // Writes one row; a column missing from `row` is left empty. Flushed at once.
  void write(const std::map<std::string, double>& row);
  const std::vector<std::string>& columns() const { return columns_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::ofstream out_;
};

// Writes `content` to `path` atomically: temp file in the same directory, fsync, rename,
// fsync of the directory. Throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace qavatar_core
