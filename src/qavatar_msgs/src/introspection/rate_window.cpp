#include "qavatar_msgs/introspection/rate_window.hpp"

#include <algorithm>
#include <cmath>

namespace qavatar_msgs::introspection {

RateWindow::RateWindow(size_t window) : window_(std::max<size_t>(window, 1)) {}

void RateWindow::add(double time_s) {
  if (arrivals_ > 0) {
    periods_s_.push_back(time_s - last_s_);
    if (periods_s_.size() > window_) periods_s_.pop_front();
  }
  last_s_ = time_s;
  ++arrivals_;
}

std::optional<RateWindow::Stats> RateWindow::stats() const {
  if (periods_s_.empty()) return std::nullopt;
  Stats s;
  s.periods = periods_s_.size();
  double sum = 0;
  s.min_s = periods_s_.front();
  s.max_s = periods_s_.front();
  for (double p : periods_s_) {
    sum += p;
    s.min_s = std::min(s.min_s, p);
    s.max_s = std::max(s.max_s, p);
  }
  const double mean = sum / static_cast<double>(s.periods);
  double sq = 0;
  for (double p : periods_s_) sq += (p - mean) * (p - mean);
  s.std_dev_s = std::sqrt(sq / static_cast<double>(s.periods));
  s.rate_hz = mean > 0 ? 1.0 / mean : 0.0;
  return s;
}

}  // namespace qavatar_msgs::introspection
