#pragma once

// What the verbs share: command-line flags translated into
// parameter overrides, BLAS reporting. (The env.* section is qavatar_sim's task_config.hpp.)
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "qavatar_core/rl/trainer.hpp"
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

// What the training verbs (train, transfer) share around a Trainer:
// Flags --task --robot --steps --seed --out --resume --threads, and their parameters (task,
// robot, seed, out, resume, threads; the env.*, sac.* and train.* sections).
std::vector<Flag> training_flags();
void declare_training_parameters(qavatar_msgs::Parameters& params, const std::string& task,
                                 const std::string& robot);
// ConfigError when `out` already has checkpoints and --resume was not given.
void require_fresh_or_resumed(const std::string& out, bool resume);
// Writes <out>/config.yaml (the resolved parameters) and appends the command to command.txt.
void record_run(const std::string& out, const qavatar_msgs::Parameters& params, int argc,
                const char* const* argv);
// Trains until done or a shutdown signal, printing a progress line (redrawn on a terminal,
// every 30 s to a log) with `extra(progress)` appended; reports how it ended on stderr.
void run_with_progress(
    const std::string& program, qavatar_core::Trainer& trainer, const std::string& out,
    const std::function<std::string(const qavatar_core::TrainingProgress&)>& extra = {});

}  // namespace qavatar_bringup
