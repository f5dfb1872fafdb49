#pragma once

// Notices a call that never returns. Fast DDS 2.9 can deadlock inside a writer when a reader
// leaves while the writer evicts a sample (a lock-order inversion between the writer, its
// flow controller and discovery: eProsima/Fast-DDS#3468, fixed in later releases); nothing
// inside the process can undo that. Each guarded call registers while it runs; a thread of the
// watchdog checks every `period` and calls `on_hung` once when one call has been running longer
// than `timeout`. The Node makes that exit the process (kExitDdsHung) so that a launcher can
// respawn it. No DDS here.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <list>
#include <mutex>
#include <string>
#include <thread>

namespace qavatar_msgs {

class CallWatchdog {
 public:
  using Clock = std::chrono::steady_clock;
  // `on_hung(what, seconds)` runs on the watchdog's thread. A timeout <= 0 checks nothing.
  CallWatchdog(std::chrono::duration<double> timeout,
               std::function<void(const std::string& what, double seconds)> on_hung,
               std::chrono::duration<double> period = std::chrono::seconds(1));
  ~CallWatchdog();
  CallWatchdog(const CallWatchdog&) = delete;
  CallWatchdog& operator=(const CallWatchdog&) = delete;

  // While a Call lives, its `what` counts as running.
  class Call {
   public:
    ~Call();
    Call(const Call&) = delete;
    Call& operator=(const Call&) = delete;

   private:
    friend class CallWatchdog;
    struct Entry {
      const std::string* what;  // the caller's; outlives the call
      Clock::time_point since;
    };
    Call(CallWatchdog* dog, std::list<Entry>::iterator it) : dog_(dog), it_(it) {}
    CallWatchdog* dog_;
    std::list<Entry>::iterator it_;
  };
  // `what` names the call in the report ("publish on /ur5e/observation") and must outlive it.
  Call watch(const std::string& what);

 private:
  void run();
  const std::chrono::duration<double> timeout_, period_;
  const std::function<void(const std::string&, double)> on_hung_;
  std::mutex mutex_;  // guards calls_ and stop_
  std::condition_variable wake_;
  std::list<Call::Entry> calls_;  // running calls, oldest first
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace qavatar_msgs
