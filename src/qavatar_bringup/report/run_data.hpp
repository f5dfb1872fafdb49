#pragma once

// One training run as `qavatar report` reads it from its run directory (the layout of
// qavatar_core/io/run_directory.hpp): config.yaml for what was run, progress.csv for the curve.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace qavatar_bringup::report {

// A progress.csv column: the rows that have a value for it, in step order.
struct Series {
  std::vector<int64_t> steps;  // time/total_timesteps
  std::vector<double> values;
};

struct RunData {
  std::string dir;   // as given on the command line
  std::string name;  // the directory's last component
  std::string node;  // config.yaml's node name ("train", "transfer", ...)
  std::map<std::string, std::string> parameters;  // config.yaml, scalars as written
  std::string task;
  std::string robot;
  std::string method;  // qavatar.method; "sac" when absent (a `qavatar train` run)
  int64_t seed = 0;
  std::map<std::string, Series> columns;  // every numeric progress.csv column by name

  // The evaluation curve (eval/mean_reward), or an empty Series.
  const Series& eval() const;
  // A column, or nullptr when the run has no value in it.
  const Series* column(const std::string& name) const;
  // QAvatar-family: the run logged an adaptive weight (train/alpha).
  bool has_alpha() const { return column("train/alpha") != nullptr; }
};

// Reads <dir>/config.yaml and <dir>/progress.csv. ConfigError naming the file when either is
// missing or malformed, or when config.yaml lacks task or seed.
RunData load_run(const std::string& dir);

// Parses progress.csv text: the header names the columns, the first is the step; empty cells
// are missing values. Exposed for tests.
std::map<std::string, Series> parse_progress_csv(const std::string& text,
                                                 const std::string& source);

// Motionless and random scores of a task on a robot, from `qavatar eval --baseline ... --json`
// lines (baselines_task_v2.jsonl).
struct Baseline {
  std::optional<double> motionless;
  std::optional<double> random;
};
// Keyed by (task, robot). ConfigError naming the file and line when a line does not parse.
std::map<std::pair<std::string, std::string>, Baseline> load_baselines(const std::string& path);

}  // namespace qavatar_bringup::report
