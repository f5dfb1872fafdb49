#pragma once

// What every training process (qavatar train, qavatar transfer, learner_node) writes besides
// the trainer's files: the run's resolved parameters and command. (The live progress line is
// rl/progress_line.hpp.)
#include <string>

namespace qavatar_core {

// <out>/config.yaml (the resolved parameters, replaced atomically) and one more line of
// <out>/command.txt (a resumed run adds one).
void record_run(const std::string& out, const std::string& resolved_yaml, int argc,
                const char* const* argv);

// "1h05m", "4m09s"; "-" for an unknown duration.
std::string format_duration(double seconds);

}  // namespace qavatar_core
