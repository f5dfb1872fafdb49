// Throttled logging, log levels and the shutdown signal's wake-up.
#include <gtest/gtest.h>

#include <csignal>
#include <thread>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/logging.hpp"
#include "qavatar_msgs/shutdown.hpp"

namespace qm = qavatar_msgs;
using namespace std::chrono_literals;

namespace {

TEST(Throttle, FirstPassesRepeatsAreHeldBackAndCountedUntilThePeriodEnds) {
  qm::Throttle throttle(0.2);
  uint64_t suppressed = 99;
  ASSERT_TRUE(throttle.allow(&suppressed));
  EXPECT_EQ(suppressed, 0u);
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(throttle.allow(&suppressed));
  std::this_thread::sleep_for(250ms);
  ASSERT_TRUE(throttle.allow(&suppressed));
  EXPECT_EQ(suppressed, 5u);
  EXPECT_FALSE(throttle.allow(&suppressed));
}

TEST(Logger, LevelsFilterAndParse) {
  qm::Logger log("n", qm::LogLevel::kWarn);
  EXPECT_FALSE(log.enabled(qm::LogLevel::kInfo));
  EXPECT_TRUE(log.enabled(qm::LogLevel::kError));
  EXPECT_EQ(qm::parse_log_level("debug"), qm::LogLevel::kDebug);
  EXPECT_THROW(qm::parse_log_level("loud"), qm::ConfigError);
}

TEST(Logger, LineCarriesLevelAndNodeName) {
  qm::Logger log("sim_node", qm::LogLevel::kInfo);
  ::testing::internal::CaptureStderr();
  log.warn("action rejected: size ", 3, ", expected ", 7);
  const std::string line = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(line.find("[WARN]"), std::string::npos) << line;
  EXPECT_NE(line.find("[sim_node]: action rejected: size 3, expected 7"), std::string::npos)
      << line;
}

TEST(Logger, ThrottledLineReportsSuppressedCount) {
  qm::Logger log("n", qm::LogLevel::kInfo);
  qm::Throttle throttle(0.1);
  ::testing::internal::CaptureStderr();
  for (int i = 0; i < 4; ++i) log.warn_throttled(throttle, "bad message");
  std::this_thread::sleep_for(150ms);
  log.warn_throttled(throttle, "bad message");
  const std::string out = ::testing::internal::GetCapturedStderr();
  size_t lines = 0;
  for (char c : out) lines += c == '\n';
  EXPECT_EQ(lines, 2u) << out;
  EXPECT_NE(out.find("(3 similar suppressed)"), std::string::npos) << out;
}

TEST(ShutdownSignal, RequestWakesWaiters) {
  qm::ShutdownSignal shutdown;
  EXPECT_FALSE(shutdown.wait_for(10ms));
  std::thread stopper([&] {
    std::this_thread::sleep_for(50ms);
    shutdown.request();
  });
  EXPECT_TRUE(shutdown.wait_for(5s));
  EXPECT_TRUE(shutdown.requested());
  EXPECT_EQ(shutdown.signal_number(), 0);
  stopper.join();
}

}  // namespace

namespace {

TEST(ShutdownSignal, SignalDeliveredToAnotherThreadStillStops) {
  qm::ShutdownSignal shutdown;
  // A thread started before or after, that does not block the signal, may receive it.
  std::thread other([] { ::raise(SIGTERM); });  // raise() targets the calling thread
  other.join();
  EXPECT_TRUE(shutdown.wait_for(5s));
  EXPECT_EQ(shutdown.signal_number(), SIGTERM);
}

TEST(ShutdownSignal, OnlyOneAtATime) {
  qm::ShutdownSignal first;
  EXPECT_THROW(qm::ShutdownSignal second, std::logic_error);
}

}  // namespace
