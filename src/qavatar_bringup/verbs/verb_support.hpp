#pragma once

// What the verbs share: command-line flags translated into
// parameter overrides, BLAS reporting. (The env.* section is qavatar_sim's task_config.hpp.)
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "qavatar_core/rl/training_run.hpp"
#include "qavatar_msgs/parameters.hpp"

namespace qavatar_bringup {

struct Flag {
  std::string name;         // "--steps"
  std::string parameter;    // "train.total_steps"
  bool takes_value = true;  // false: a switch that sets a bool parameter to true
  std::string help;
};

// Applies argv to `params`: `--config F` (= --params-file F), `-p name:=value`, and each of
// `flags` as an override of its parameter. Returns true when --help was given (the caller
// prints usage and exits 0). Errors: ConfigError naming the argument.
bool parse_verb_args(qavatar_msgs::Parameters& params, const std::vector<Flag>& flags, int argc,
                     const char* const* argv);
std::string flags_help(const std::vector<Flag>& flags);

// "blas: openblas (/path)"; warns on stderr when LibTorch runs on the reference BLAS.
void report_blas(const std::string& program);

// What the training verbs (train, transfer) share around a TrainingRun:
// Flags --task --robot --steps --seed --out --resume --threads, and their parameters (task,
// robot, out, the env.* section and the training run's; with `with_method` source and qavatar.*).
std::vector<Flag> training_flags();
void declare_training_parameters(qavatar_msgs::Parameters& params, const std::string& task,
                                 const std::string& robot, bool with_method);
// Writes <out>/config.yaml (the resolved parameters) and appends the command to command.txt.
void record_run(const std::string& out, const qavatar_msgs::Parameters& params, int argc,
                const char* const* argv);
// Trains until done or a shutdown signal, printing a progress line (redrawn on a terminal,
// every 30 s to a log) with the method's text appended; reports how it ended on stderr.
void run_with_progress(const std::string& program, qavatar_core::TrainingRun& run);

}  // namespace qavatar_bringup
