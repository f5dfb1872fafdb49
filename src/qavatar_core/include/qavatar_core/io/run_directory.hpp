#pragma once

// What every training process (qavatar train, qavatar transfer, learner_node) writes besides
// the trainer's files: the run's resolved parameters and command, and the live progress line.
#include <chrono>
#include <functional>
#include <string>

#include "qavatar_core/rl/trainer.hpp"

namespace qavatar_core {

// <out>/config.yaml (the resolved parameters, replaced atomically) and one more line of
// <out>/command.txt (a resumed run adds one).
void record_run(const std::string& out, const std::string& resolved_yaml, int argc,
                const char* const* argv);

// "1h05m", "4m09s"; "-" for an unknown duration.
std::string format_duration(double seconds);

// The progress line on stderr: "step N/M (p%)  r steps/s  ETA t  eval m ± s @k (best b)" and
// the caller's extra text. Redrawn in place on a terminal; a log file gets a line every 30 s
// (and the last one).
class ProgressLine {
 public:
  using Extra = std::function<std::string(const TrainingProgress&)>;
  explicit ProgressLine(Extra extra = {});
  void report(const TrainingProgress& p);
  // Ends a redrawn line (a terminal needs the newline).
  void finish();

 private:
  Extra extra_;
  bool tty_;
  std::chrono::steady_clock::time_point last_line_;
};

}  // namespace qavatar_core
