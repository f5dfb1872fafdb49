#pragma once

// One training run as `qavatar report` reads it from its run directory (the layout of
// qavatar_core/io/run_directory.hpp): config.yaml for what was run, progress.csv for the curve.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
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
  std::map<std::string, Series> columns;          // every numeric progress.csv column by name
  std::string curve_column = "eval/mean_reward";  // the column the report scores
  // alpha.csv's columns, a row per α estimate (QAvatar-family runs of builds that write it).
  std::map<std::string, Series> alpha_estimates;
  std::optional<int> task_version;  // task.yaml's (runs of builds that write it)
  // snapshot_evals.jsonl's mean returns by step (scripts/evaluate-snapshots: each saved agent
  // evaluated over more episodes than the in-training evaluation), and their episodes.
  Series snapshots;
  int snapshot_episodes = 0;

  // The curve the report scores (curve_column: the evaluations unless --curve), or an empty
  // Series.
  const Series& curve() const;
  // A column, or nullptr when the run has no value in it.
  const Series* column(const std::string& name) const;
  // QAvatar-family: the run logged an adaptive weight (train/alpha).
  bool has_alpha() const { return column("train/alpha") != nullptr; }
};

// Reads <dir>/config.yaml and <dir>/progress.csv, and alpha.csv, task.yaml and
// snapshot_evals.jsonl when present. ConfigError naming the file when one is malformed, when
// config.yaml or progress.csv is missing, or when config.yaml lacks task or seed.
// `curve_column` is the progress.csv column the report scores; ConfigError when it has no value.
RunData load_run(const std::string& dir, const std::string& curve_column = "eval/mean_reward");

// Parses progress.csv text: the header names the columns, the first is the step; empty cells
// are missing values. Steps increase strictly, or may repeat with `repeated_steps` (alpha.csv:
// more than one update per transition can estimate twice at one step). Exposed for tests.
std::map<std::string, Series> parse_progress_csv(const std::string& text, const std::string& source,
                                                 bool repeated_steps = false);

// Parses snapshot_evals.jsonl text into `run.snapshots` and `run.snapshot_episodes`: a JSON
// object a line with integer "steps", "episodes" and a number "mean_return"; steps increase
// strictly and every line has the same episodes. Exposed for tests.
void parse_snapshot_evals(const std::string& text, const std::string& source, RunData& run);

// The task as the report names it: "door", or "door v3" for a run that recorded its version
// (runs of two versions of a task are different tasks: their scores are not comparable).
std::string task_name(const RunData& run);

// Motionless and random scores of a task on a robot, from `qavatar eval --baseline ... --json`
// lines (baselines_task_v3.jsonl).
struct Baseline {
  std::optional<double> motionless;
  std::optional<double> random;
};
// Keyed by (task, robot, task version); a line without task_version has version -1 and
// stands for any run without a recorded version.
using Baselines = std::map<std::tuple<std::string, std::string, int>, Baseline>;
// ConfigError naming the file and line when a line does not parse.
Baselines load_baselines(const std::string& path);
// A run's baseline: of its own task version, else of a line without one; for a run that did
// not record its version, else the one version the baselines give for its task and robot
// (with `*assumed` set to it). nullptr for none.
const Baseline* find_baseline(const Baselines& baselines, const RunData& run, int* assumed);

}  // namespace qavatar_bringup::report
