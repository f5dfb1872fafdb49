#include "report/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>

namespace qavatar_bringup::report {

std::vector<double> trailing_moving_average(const std::vector<double>& values, int window) {
  if (window < 1) throw std::invalid_argument("moving average window must be >= 1");
  std::vector<double> out(values.size());
  double sum = 0.0;
  for (size_t i = 0; i < values.size(); ++i) {
    sum += values[i];
    if (i >= static_cast<size_t>(window)) sum -= values[i - window];
    out[i] = sum / static_cast<double>(std::min<size_t>(i + 1, window));
  }
  return out;
}

ThresholdTime time_to_threshold(const std::vector<int64_t>& steps,
                                const std::vector<double>& values, double threshold, int window) {
  if (steps.empty() || steps.size() != values.size()) {
    throw std::invalid_argument("time_to_threshold needs as many steps as values, at least one");
  }
  const auto smoothed = trailing_moving_average(values, window);
  for (size_t i = 0; i < smoothed.size(); ++i) {
    if (smoothed[i] >= threshold) return {true, steps[i]};
  }
  return {false, steps.back()};
}

double mean(const std::vector<double>& values) {
  if (values.empty()) throw std::invalid_argument("mean of no values");
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double sample_std(const std::vector<double>& values) {
  if (values.size() < 2) return 0.0;
  const double m = mean(values);
  double ss = 0.0;
  for (double v : values) ss += (v - m) * (v - m);
  return std::sqrt(ss / static_cast<double>(values.size() - 1));
}

double interquartile_mean(std::vector<double> values) {
  if (values.empty()) throw std::invalid_argument("IQM of no values");
  std::sort(values.begin(), values.end());
  const size_t cut = values.size() / 4;  // floor(0.25 n), as scipy.stats.trim_mean
  const std::vector<double> middle(values.begin() + cut, values.end() - cut);
  return mean(middle);
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("quantile of no values");
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(pos));
  const size_t above = std::min(below + 1, values.size() - 1);
  const double frac = pos - static_cast<double>(below);
  return values[below] + frac * (values[above] - values[below]);
}

uint64_t draw_index(std::mt19937_64& rng, uint64_t n) {
  if (n == 0) throw std::invalid_argument("draw_index from an empty range");
  // Accept only draws below the largest multiple of n, so every residue is equally likely.
  const uint64_t limit =
      std::numeric_limits<uint64_t>::max() - (std::numeric_limits<uint64_t>::max() % n + 1) % n;
  uint64_t x = rng();
  while (x > limit) x = rng();
  return x % n;
}

namespace {

Interval percentile_interval(const std::vector<double>& statistics, double level) {
  return {quantile(statistics, (1.0 - level) / 2.0), quantile(statistics, (1.0 + level) / 2.0)};
}

void check_resamples(int resamples, double level) {
  if (resamples < 1) throw std::invalid_argument("bootstrap needs at least one resample");
  if (!(level > 0.0 && level < 1.0)) throw std::invalid_argument("level must be in (0, 1)");
}

}  // namespace

Interval bootstrap_mean_ci(const std::vector<double>& values, int resamples, double level,
                           std::mt19937_64& rng) {
  check_resamples(resamples, level);
  if (values.empty()) throw std::invalid_argument("bootstrap of no values");
  std::vector<double> means(resamples);
  for (double& m : means) {
    double sum = 0.0;
    for (size_t i = 0; i < values.size(); ++i) sum += values[draw_index(rng, values.size())];
    m = sum / static_cast<double>(values.size());
  }
  return percentile_interval(means, level);
}

Interval stratified_bootstrap_iqm_ci(const std::vector<std::vector<double>>& strata, int resamples,
                                     double level, std::mt19937_64& rng) {
  check_resamples(resamples, level);
  if (strata.empty()) throw std::invalid_argument("stratified bootstrap of no strata");
  std::vector<double> iqms(resamples);
  std::vector<double> pooled;
  for (double& iqm : iqms) {
    pooled.clear();
    for (const auto& s : strata) {
      if (s.empty()) throw std::invalid_argument("stratified bootstrap with an empty stratum");
      for (size_t i = 0; i < s.size(); ++i) pooled.push_back(s[draw_index(rng, s.size())]);
    }
    iqm = interquartile_mean(pooled);
  }
  return percentile_interval(iqms, level);
}

namespace {

void check_paired_strata(const std::vector<std::vector<double>>& x,
                         const std::vector<std::vector<double>>& y) {
  if (x.empty() || x.size() != y.size()) {
    throw std::invalid_argument("probability of improvement needs the same tasks for both");
  }
  for (size_t k = 0; k < x.size(); ++k) {
    if (x[k].empty() || y[k].empty()) {
      throw std::invalid_argument("probability of improvement with a task without scores");
    }
  }
}

double pairs_won(const std::vector<double>& x, const std::vector<double>& y) {
  double won = 0.0;
  for (double a : x) {
    for (double b : y) won += a > b ? 1.0 : (a == b ? 0.5 : 0.0);
  }
  return won / static_cast<double>(x.size() * y.size());
}

std::vector<double> resample(const std::vector<double>& v, std::mt19937_64& rng) {
  std::vector<double> out(v.size());
  for (double& o : out) o = v[draw_index(rng, v.size())];
  return out;
}

}  // namespace

double probability_of_improvement(const std::vector<std::vector<double>>& x,
                                  const std::vector<std::vector<double>>& y) {
  check_paired_strata(x, y);
  double sum = 0.0;
  for (size_t k = 0; k < x.size(); ++k) sum += pairs_won(x[k], y[k]);
  return sum / static_cast<double>(x.size());
}

Interval stratified_bootstrap_poi_ci(const std::vector<std::vector<double>>& x,
                                     const std::vector<std::vector<double>>& y, int resamples,
                                     double level, std::mt19937_64& rng) {
  check_resamples(resamples, level);
  check_paired_strata(x, y);
  std::vector<double> estimates(resamples);
  for (double& e : estimates) {
    double sum = 0.0;
    for (size_t k = 0; k < x.size(); ++k)
      sum += pairs_won(resample(x[k], rng), resample(y[k], rng));
    e = sum / static_cast<double>(x.size());
  }
  return percentile_interval(estimates, level);
}

std::vector<CurvePoint> mean_curve(const std::vector<Curve>& runs, int resamples, double level,
                                   std::mt19937_64& rng) {
  std::map<int64_t, std::vector<double>> by_step;
  for (const auto& run : runs) {
    if (run.steps.size() != run.values.size()) {
      throw std::invalid_argument("a curve needs as many steps as values");
    }
    for (size_t i = 0; i < run.steps.size(); ++i) by_step[run.steps[i]].push_back(run.values[i]);
  }
  std::vector<CurvePoint> out;
  for (const auto& [step, values] : by_step) {
    CurvePoint p;
    p.step = step;
    p.mean = mean(values);
    p.runs = static_cast<int>(values.size());
    if (values.size() >= 2) {
      p.has_interval = true;
      p.interval = bootstrap_mean_ci(values, resamples, level, rng);
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace qavatar_bringup::report
