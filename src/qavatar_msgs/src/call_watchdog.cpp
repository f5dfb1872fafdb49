#include "qavatar_msgs/call_watchdog.hpp"

namespace qavatar_msgs {

CallWatchdog::CallWatchdog(std::chrono::duration<double> timeout,
                           std::function<void(const std::string&, double)> on_hung,
                           std::chrono::duration<double> period)
    : timeout_(timeout), period_(period), on_hung_(std::move(on_hung)) {
  if (timeout_.count() > 0) thread_ = std::thread([this] { run(); });
}

CallWatchdog::~CallWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

CallWatchdog::Call CallWatchdog::watch(const std::string& what) {
  std::lock_guard<std::mutex> lock(mutex_);
  calls_.push_back({&what, Clock::now()});
  return Call(this, std::prev(calls_.end()));
}

CallWatchdog::Call::~Call() {
  std::lock_guard<std::mutex> lock(dog_->mutex_);
  dog_->calls_.erase(it_);
}

void CallWatchdog::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  bool reported = false;
  while (!stop_) {
    wake_.wait_for(lock, period_);
    if (stop_ || reported || calls_.empty()) continue;
    // Calls start in list order, so the front is the oldest.
    const double seconds =
        std::chrono::duration<double>(Clock::now() - calls_.front().since).count();
    if (seconds <= timeout_.count()) continue;
    const std::string what = *calls_.front().what;
    reported = true;  // once: whatever on_hung does, it is not called again
    lock.unlock();
    on_hung_(what, seconds);
    lock.lock();
  }
}

}  // namespace qavatar_msgs
