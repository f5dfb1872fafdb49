#pragma once

// What the `qavatar train` and `qavatar eval` verbs share: command-line flags translated into
// parameter overrides, the env.* parameter section, BLAS reporting.
#include <map>
#include <string>
#include <vector>

#include "qavatar_msgs/parameters.hpp"

namespace qavatar_bringup {

struct Flag {
  std::string name;        // "--steps"
  std::string parameter;   // "train.total_steps"
  bool takes_value = true; // false: a switch that sets a bool parameter to true
  std::string help;
};

// Applies argv to `params`: `--config F` (= --params-file F), `-p name:=value`, and each of
// `flags` as an override of its parameter. Returns true when --help was given (the caller
// prints usage and exits 0). Errors: ConfigError naming the argument.
bool parse_verb_args(qavatar_msgs::Parameters& params, const std::vector<Flag>& flags, int argc,
                     const char* const* argv);
std::string flags_help(const std::vector<Flag>& flags);

// env.horizon, env.horizon_is_terminal, env.initial_noise, env.reward_shaping, env.reward_scale
void declare_env_parameters(qavatar_msgs::Parameters& params);
std::map<std::string, double> env_config_from_parameters(const qavatar_msgs::Parameters& params);

// "blas: openblas (/path)"; warns on stderr when LibTorch runs on the reference BLAS.
void report_blas(const std::string& program);

}  // namespace qavatar_bringup
