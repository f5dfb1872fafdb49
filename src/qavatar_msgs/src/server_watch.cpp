#include "server_watch.hpp"

namespace qavatar_msgs::detail {

ServerWatch::ServerWatch(const Logger& log, std::set<Prefix> servers, std::string text,
                         std::chrono::duration<double> first, std::chrono::duration<double> period)
    : log_(log),
      servers_(std::move(servers)),
      text_(std::move(text)),
      first_(first),
      period_(period),
      thread_([this] { run(); }) {}

ServerWatch::~ServerWatch() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void ServerWatch::seen(const Prefix& p, bool present) {
  if (servers_.count(p) == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (present && reached_.insert(p).second) {
    log_.info("reached the discovery server ", p, " (ROS_DISCOVERY_SERVER '", text_, "')");
  } else if (!present && reached_.erase(p) > 0 && reached_.empty()) {
    log_.warn("lost the discovery server ", p,
              ": matched endpoints stay matched, new ones are "
              "found once a server is back; retrying (ROS_DISCOVERY_SERVER '",
              text_, "')");
  }
}

void ServerWatch::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto wait = first_;
  for (;;) {
    if (wake_.wait_for(lock, wait, [this] { return stop_; })) return;
    if (reached_.empty()) {
      log_.warn("no discovery server reached yet (ROS_DISCOVERY_SERVER '", text_,
                "'): is it running, is its address reachable from this host? Retrying");
    }
    wait = period_;
  }
}

}  // namespace qavatar_msgs::detail
