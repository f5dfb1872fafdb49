#include "qavatar_msgs/shutdown.hpp"

#include <csignal>
#include <ctime>
#include <stdexcept>

namespace qavatar_msgs {

namespace {
sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}
}  // namespace

ShutdownSignal::ShutdownSignal() {
  const sigset_t set = stop_signals();
  if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) {
    throw std::runtime_error("cannot block SIGINT/SIGTERM");
  }
  watcher_ = std::thread([this] { watch(); });
}

ShutdownSignal::~ShutdownSignal() {
  closing_ = true;
  watcher_.join();
}

void ShutdownSignal::watch() {
  const sigset_t set = stop_signals();
  const timespec poll{0, 50 * 1000 * 1000};  // re-check closing_ every 50 ms
  while (!closing_) {
    const int sig = sigtimedwait(&set, nullptr, &poll);
    if (sig > 0) {
      signal_ = sig;
      request();
    }
  }
}

void ShutdownSignal::request() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    requested_ = true;
  }
  wake_.notify_all();
}

bool ShutdownSignal::wait_for(std::chrono::duration<double> timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return wake_.wait_for(lock, timeout, [this] { return requested_.load(); });
}

void ShutdownSignal::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait(lock, [this] { return requested_.load(); });
}

}  // namespace qavatar_msgs
