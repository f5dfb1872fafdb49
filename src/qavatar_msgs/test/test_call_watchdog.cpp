// The watchdog that turns a DDS call that never returns into a report (the Node then exits
// for its launcher): calls within the timeout are never reported, one beyond it is reported
// once with its name, and a timeout of 0 checks nothing. Short timeouts, so this takes ~2 s.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "qavatar_msgs/call_watchdog.hpp"

namespace qm = qavatar_msgs;
using namespace std::chrono_literals;

namespace {

struct Reports {
  std::mutex mutex;
  std::vector<std::pair<std::string, double>> seen;
  std::function<void(const std::string&, double)> sink() {
    return [this](const std::string& what, double seconds) {
      std::lock_guard<std::mutex> lock(mutex);
      seen.emplace_back(what, seconds);
    };
  }
  size_t count() {
    std::lock_guard<std::mutex> lock(mutex);
    return seen.size();
  }
};

TEST(CallWatchdog, CallsWithinTheTimeoutAreNeverReported) {
  Reports r;
  qm::CallWatchdog dog(300ms, r.sink(), 20ms);
  const std::string what = "publish on /ur5e/observation";
  for (int i = 0; i < 40; ++i) {  // 40 calls of 10 ms, 400 ms in all: each well within
    const auto call = dog.watch(what);
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(r.count(), 0u);
}

TEST(CallWatchdog, ACallBeyondTheTimeoutIsReportedOnceWithItsName) {
  Reports r;
  qm::CallWatchdog dog(200ms, r.sink(), 20ms);
  const std::string quick = "status of the writer of /ur5e/transition";
  const std::string hung = "publish on /ur5e/robot_state";
  {
    const auto stuck = dog.watch(hung);
    for (int i = 0; i < 10; ++i) {  // other calls come and go meanwhile
      const auto call = dog.watch(quick);
      std::this_thread::sleep_for(40ms);
    }
  }
  std::this_thread::sleep_for(200ms);
  ASSERT_EQ(r.count(), 1u);
  std::lock_guard<std::mutex> lock(r.mutex);
  EXPECT_EQ(r.seen[0].first, hung);
  EXPECT_GE(r.seen[0].second, 0.2);
}

TEST(CallWatchdog, ATimeoutOfZeroChecksNothing) {
  Reports r;
  {
    qm::CallWatchdog dog(0s, r.sink(), 10ms);
    const std::string what = "publish on /qavatar/policy";
    const auto call = dog.watch(what);
    std::this_thread::sleep_for(100ms);
  }
  EXPECT_EQ(r.count(), 0u);
}

}  // namespace
