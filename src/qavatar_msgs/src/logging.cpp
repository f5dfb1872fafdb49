#include "qavatar_msgs/logging.hpp"

#include <cstdio>
#include <cstdlib>

#include "qavatar_msgs/errors.hpp"

namespace qavatar_msgs {

LogLevel parse_log_level(const std::string& name) {
  if (name == "debug") return LogLevel::kDebug;
  if (name == "info") return LogLevel::kInfo;
  if (name == "warn") return LogLevel::kWarn;
  if (name == "error") return LogLevel::kError;
  throw ConfigError("unknown log level '" + name + "' (expected debug, info, warn or error)");
}

bool Throttle::allow(uint64_t* suppressed) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (!first_ && now - last_ < period_) {
    ++suppressed_;
    return false;
  }
  first_ = false;
  last_ = now;
  *suppressed = suppressed_;
  suppressed_ = 0;
  return true;
}

namespace {
LogLevel level_from_environment() {
  const char* env = std::getenv("QAVATAR_LOG_LEVEL");
  if (env == nullptr || *env == '\0') return LogLevel::kInfo;
  try {
    return parse_log_level(env);
  } catch (const ConfigError&) {
    return LogLevel::kInfo;  // a bad variable must not stop a node; stay at info
  }
}

const char* level_tag(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return "DEBUG";
    case LogLevel::kInfo:
      return "INFO";
    case LogLevel::kWarn:
      return "WARN";
    case LogLevel::kError:
      return "ERROR";
  }
  return "?";
}
}  // namespace

Logger::Logger(std::string name) : Logger(std::move(name), level_from_environment()) {}

Logger::Logger(std::string name, LogLevel min_level)
    : name_(std::move(name)), min_level_(min_level) {}

void Logger::write(LogLevel level, const std::string& text) const {
  if (!enabled(level)) return;
  const double t =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  // One fprintf per line keeps lines from several threads whole.
  std::fprintf(stderr, "[%s] [%.6f] [%s]: %s\n", level_tag(level), t, name_.c_str(), text.c_str());
}

}  // namespace qavatar_msgs
