#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <sstream>
#include <string>

namespace qavatar_msgs {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

// Parses "debug" | "info" | "warn" | "error"; throws ConfigError otherwise.
LogLevel parse_log_level(const std::string& name);

// Limits a repeated message to one line per period; counts what it suppressed.
// Thread-safe; keep one per call site (e.g. as a member next to the counter it reports).
class Throttle {
 public:
  explicit Throttle(double period_s) : period_(std::chrono::duration<double>(period_s)) {}
  // True when a line may be printed now; `suppressed` then receives how many were held back.
  bool allow(uint64_t* suppressed);

 private:
  std::mutex mutex_;
  std::chrono::duration<double> period_;
  std::chrono::steady_clock::time_point last_{};
  bool first_ = true;
  uint64_t suppressed_ = 0;
};

// Leveled logger for one node: "[WARN] [1702550000.123456] [sim_node]: text" on stderr.
// The minimum level comes from QAVATAR_LOG_LEVEL (default info) unless set explicitly.
class Logger {
 public:
  explicit Logger(std::string name);
  Logger(std::string name, LogLevel min_level);

  const std::string& name() const { return name_; }
  bool enabled(LogLevel level) const { return level >= min_level_; }
  void write(LogLevel level, const std::string& text) const;

  template <typename... Args>
  void debug(const Args&... args) const {
    emit(LogLevel::kDebug, args...);
  }
  template <typename... Args>
  void info(const Args&... args) const {
    emit(LogLevel::kInfo, args...);
  }
  template <typename... Args>
  void warn(const Args&... args) const {
    emit(LogLevel::kWarn, args...);
  }
  template <typename... Args>
  void error(const Args&... args) const {
    emit(LogLevel::kError, args...);
  }

  // For loops and callbacks: at most one line per throttle period.
  template <typename... Args>
  void warn_throttled(Throttle& throttle, const Args&... args) const {
    throttled(LogLevel::kWarn, throttle, args...);
  }
  template <typename... Args>
  void info_throttled(Throttle& throttle, const Args&... args) const {
    throttled(LogLevel::kInfo, throttle, args...);
  }

 private:
  template <typename... Args>
  void emit(LogLevel level, const Args&... args) const {
    if (!enabled(level)) return;
    std::ostringstream out;
    (out << ... << args);
    write(level, out.str());
  }
  template <typename... Args>
  void throttled(LogLevel level, Throttle& throttle, const Args&... args) const {
    if (!enabled(level)) return;
    uint64_t suppressed = 0;
    if (!throttle.allow(&suppressed)) return;
    std::ostringstream out;
    (out << ... << args);
    if (suppressed > 0) out << " (" << suppressed << " similar suppressed)";
    write(level, out.str());
  }

  std::string name_;
  LogLevel min_level_;
};

}  // namespace qavatar_msgs
