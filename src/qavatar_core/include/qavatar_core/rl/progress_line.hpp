#pragma once

// The live progress line of every training process (qavatar train, qavatar transfer,
// learner_node).
#include <chrono>
#include <functional>
#include <string>

#include "qavatar_core/rl/trainer.hpp"

namespace qavatar_core {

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
