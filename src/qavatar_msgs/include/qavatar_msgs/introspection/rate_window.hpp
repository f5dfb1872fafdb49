#pragma once

// The statistics of `qavatar topic hz`: arrival periods over a sliding window.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

namespace qavatar_msgs::introspection {

class RateWindow {
 public:
  struct Stats {
    size_t periods = 0;    // periods in the window
    double rate_hz = 0;    // 1 / mean period
    double min_s = 0;      // shortest period
    double max_s = 0;      // longest period
    double std_dev_s = 0;  // population standard deviation of the periods
  };

  // `window`: how many periods are kept (>= 1).
  explicit RateWindow(size_t window);

  // A sample arrived at `time_s` (monotonic seconds).
  void add(double time_s);
  uint64_t arrivals() const { return arrivals_; }
  // nullopt until two samples arrived.
  std::optional<Stats> stats() const;

 private:
  size_t window_;
  uint64_t arrivals_ = 0;
  double last_s_ = 0;
  std::deque<double> periods_s_;
};

}  // namespace qavatar_msgs::introspection
