#include "qavatar_core/rl/progress_line.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "qavatar_core/io/run_directory.hpp"

namespace qavatar_core {

ProgressLine::ProgressLine(Extra extra)
    : extra_(std::move(extra)),
      tty_(::isatty(STDERR_FILENO) != 0),
      last_line_(std::chrono::steady_clock::now() - std::chrono::hours(1)) {}

void ProgressLine::report(const TrainingProgress& p) {
  char buf[256];
  std::string eval = "-";
  if (p.has_eval) {
    char e[96];
    std::snprintf(e, sizeof e, "%.1f ± %.1f @%lld (best %.1f)", p.last_eval_mean, p.last_eval_std,
                  static_cast<long long>(p.last_eval_step), p.best_eval_mean);
    eval = e;
  }
  std::snprintf(buf, sizeof buf, "step %lld/%lld (%.1f%%)  %.1f steps/s  ETA %s  eval %s",
                static_cast<long long>(p.steps), static_cast<long long>(p.total_steps),
                100.0 * static_cast<double>(p.steps) /
                    static_cast<double>(std::max<int64_t>(p.total_steps, 1)),
                p.steps_per_s, format_duration(p.eta_s).c_str(), eval.c_str());
  const std::string line = buf + (extra_ ? extra_(p) : std::string());
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  if (now - last_line_ < std::chrono::seconds(30) && p.steps < p.total_steps) return;
  last_line_ = now;
  std::fprintf(stderr, "%s\n", line.c_str());
}

void ProgressLine::finish() {
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace qavatar_core
