#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace qavatar_msgs {

// Turns SIGINT/SIGTERM into a flag and a wake-up, safely from any thread: the handler only
// writes to a pipe, and a dedicated watcher thread sets the flag and notifies. One instance per
// process at a time (construct it early in main); the previous handlers come back when it is
// destroyed.
class ShutdownSignal {
 public:
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  bool requested() const { return requested_.load(); }
  // Stops the node as a signal would (end of a scripted run, a fatal condition).
  void request();
  // Waits up to `timeout`; true when a stop was requested.
  bool wait_for(std::chrono::duration<double> timeout);
  void wait();
  // The signal that stopped the node, or 0.
  int signal_number() const { return signal_.load(); }

 private:
  void watch();

  std::atomic<bool> requested_{false};
  std::atomic<bool> closing_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  std::thread watcher_;
};

}  // namespace qavatar_msgs
