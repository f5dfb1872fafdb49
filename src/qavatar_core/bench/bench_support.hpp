#pragma once

// What the learning benchmarks share: clocks, medians, the sgemm peak of this machine, MLP
// multiply-accumulate counts, and one-JSON-object-per-line output.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include <torch/torch.h>

namespace qavatar_core::bench {

// Thread CPU time: on a shared machine it excludes time this thread waited for a core.
inline double cpu_s() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

inline double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Multiply-accumulates per sample of a dense MLP.
inline int64_t mlp_macs(const std::vector<int64_t>& widths) {
  int64_t macs = 0;
  for (size_t i = 0; i + 1 < widths.size(); ++i) macs += widths[i] * widths[i + 1];
  return macs;
}

// Single-thread sgemm throughput at 256x256x256, GFLOP/s, measured for `seconds`.
inline double sgemm_gflops(double seconds) {
  const torch::Tensor a = torch::randn({256, 256}), b = torch::randn({256, 256});
  torch::Tensor c = torch::empty({256, 256});
  for (int i = 0; i < 50; ++i) torch::mm_out(c, a, b);
  int64_t iters = 0;
  const double start = now_s();
  double elapsed = 0;
  while (elapsed < seconds) {
    for (int i = 0; i < 100; ++i) torch::mm_out(c, a, b);
    iters += 100;
    elapsed = now_s() - start;
  }
  return 2.0 * 256 * 256 * 256 * iters / elapsed / 1e9;
}

inline std::string fmt(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", v);
  return text;
}

inline void emit(const std::string& bench, const std::string& metric, double value,
                 const std::string& extra = "") {
  std::printf("{\"bench\":\"%s\",\"metric\":\"%s\",\"value\":%s%s}\n", bench.c_str(),
              metric.c_str(), fmt(value).c_str(), extra.c_str());
  std::fflush(stdout);
}

}  // namespace qavatar_core::bench
