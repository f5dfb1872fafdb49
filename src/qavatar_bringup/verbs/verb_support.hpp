#pragma once

// What the `qavatar train` and `qavatar eval` verbs share: command-line flags translated into
// parameter overrides, BLAS reporting. (The env.* section is qavatar_sim's task_config.hpp.)
#include <map>
#include <string>
#include <vector>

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

}  // namespace qavatar_bringup
