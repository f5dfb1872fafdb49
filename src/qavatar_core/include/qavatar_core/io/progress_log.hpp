#pragma once

// progress.csv: one row per log interval, columns fixed when the log is opened, SB3-like keys
// ("time/total_timesteps", "eval/mean_reward", ...). No LibTorch.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "qavatar_core/io/atomic_file.hpp"

namespace qavatar_core {

class ProgressLog {
 public:
  // Creates `path` with a header row. With resume_at_steps >= 0 an existing log is kept up
  // to and including the rows whose first column is <= resume_at_steps (rows written after
  // the checkpoint being resumed are dropped, so the curve has no duplicates, and so is a row
  // torn by a crash: one without its '\n'); its header must equal `columns` (else ConfigError
  // naming both). Either way the file is replaced atomically, then rows are appended
  // (AppendFile: see qavatar_core/io/atomic_file.hpp for why appends stay safe).
  ProgressLog(std::string path, std::vector<std::string> columns, int64_t resume_at_steps = -1);

  // Appends one row; a column missing from `row` is left empty. In the kernel on return.
  void write(const std::map<std::string, double>& row);

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::optional<AppendFile> out_;  // opened once the file has been replaced
};

}  // namespace qavatar_core
