#pragma once

// The statistics of `qavatar report`, free of I/O so tests can pin them on small inputs.
// Every random draw comes from a caller-seeded std::mt19937_64 (its output sequence is fixed by
// the C++ standard) through draw_index(), so results are identical across standard libraries.
#include <cstdint>
#include <random>
#include <vector>

namespace qavatar_bringup::report {

// out[i] = mean of values[max(0, i - window + 1) .. i]: trailing, so an evaluation is never
// smoothed with later ones; the first window - 1 points average what exists so far.
std::vector<double> trailing_moving_average(const std::vector<double>& values, int window);

struct ThresholdTime {
  bool reached = false;
  int64_t step = 0;  // first step whose smoothed value >= threshold; else the last step (budget)
};
// First evaluation at which the trailing moving average (window evaluations) reaches
// `threshold`. `steps` and `values` are one run's evaluations in step order (same length >= 1).
ThresholdTime time_to_threshold(const std::vector<int64_t>& steps,
                                const std::vector<double>& values, double threshold,
                                int window = 3);

// Interquartile mean as rliable computes it (scipy.stats.trim_mean(x, 0.25)): sort, drop
// floor(n / 4) values from each end, average the rest. No fractional weights: scipy cuts
// whole values only ("slices off less if proportion results in a non-integer slice index").
double interquartile_mean(std::vector<double> values);

// Quantile with linear interpolation between order statistics (numpy's default, "type 7").
double quantile(std::vector<double> values, double q);

struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

// Uniform integer in [0, n) from the generator's raw output by rejection (no modulo bias and no
// implementation-defined std::uniform_int_distribution).
uint64_t draw_index(std::mt19937_64& rng, uint64_t n);

// Percentile bootstrap of the mean of `values`: `resamples` resamples of size n with
// replacement; the (1 - level) / 2 and (1 + level) / 2 quantiles of their means.
Interval bootstrap_mean_ci(const std::vector<double>& values, int resamples, double level,
                           std::mt19937_64& rng);

// Stratified bootstrap of the IQM (rliable's protocol): each resample draws, within every
// stratum (task) independently, as many scores as it has, with replacement; pools the strata;
// takes the IQM. Percentile interval at `level`. Strata may differ in size; none may be empty.
Interval stratified_bootstrap_iqm_ci(const std::vector<std::vector<double>>& strata, int resamples,
                                     double level, std::mt19937_64& rng);

// Probability of improvement P(X > Y) as rliable defines it: for each task (stratum), the
// Mann-Whitney statistic over every pair (x_i, y_j) — 1 when x_i > y_j, 1/2 on a tie, 0 else —
// divided by n·m; then the mean over tasks. x[k] and y[k] are the two methods' scores on task k
// (normalised or not: the statistic only compares them within a task); none may be empty.
double probability_of_improvement(const std::vector<std::vector<double>>& x,
                                  const std::vector<std::vector<double>>& y);
// Its stratified bootstrap interval: each resample draws, within every task and for each method
// independently, as many scores as it has, with replacement. Percentile interval at `level`.
Interval stratified_bootstrap_poi_ci(const std::vector<std::vector<double>>& x,
                                     const std::vector<std::vector<double>>& y, int resamples,
                                     double level, std::mt19937_64& rng);

// A point of a curve averaged over runs: at `step`, the mean over the runs that have an
// evaluation there (`runs` of them), and its bootstrap interval when runs >= 2.
struct CurvePoint {
  int64_t step = 0;
  double mean = 0.0;
  int runs = 0;
  bool has_interval = false;
  Interval interval;
};
struct Curve {
  std::vector<int64_t> steps;  // strictly increasing
  std::vector<double> values;  // same length
};
// Curves of unequal length (or with gaps) are aligned by step: each step that any run
// evaluated gets the runs that have it. The interval is bootstrap_mean_ci at that step, with
// one generator carried across steps (deterministic for a given seed and input).
std::vector<CurvePoint> mean_curve(const std::vector<Curve>& runs, int resamples, double level,
                                   std::mt19937_64& rng);

double mean(const std::vector<double>& values);
// Sample standard deviation (n - 1 in the denominator); 0 for fewer than two values.
double sample_std(const std::vector<double>& values);

}  // namespace qavatar_bringup::report
