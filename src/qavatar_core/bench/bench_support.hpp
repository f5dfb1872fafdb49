#pragma once

// What the learning benchmarks share: clocks, medians, the sgemm peak of this machine, MLP
// multiply-accumulate counts, one-JSON-object-per-line output, and the update benchmarks'
// command line.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "qavatar_core/nn/torch_api.hpp"

#include "qavatar_core/blas_backend.hpp"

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

// A figure's fields (nlohmann, in the order written); numbers with 4 significant digits.
using Json = nlohmann::ordered_json;
inline Json num(double v) { return std::isfinite(v) ? Json(std::stod(fmt(v))) : Json(nullptr); }
// `a` with the fields of `b` added after its own.
inline Json with(Json a, const Json& b) {
  for (const auto& [k, v] : b.items()) a[k] = v;
  return a;
}

// One JSON line: {"bench": ..., "metric": ..., "value": ..., <extra's fields>}.
inline void emit(const std::string& bench, const std::string& metric, double value,
                 const Json& extra = Json::object()) {
  const Json line = with({{"bench", bench}, {"metric", metric}, {"value", num(value)}}, extra);
  std::printf("%s\n", line.dump().c_str());
  std::fflush(stdout);
}

// The update benchmarks' command line: --updates N --rounds R --threads T
// --faster-blas-kernel. Returns -1 to go on, else the exit code (usage printed: 0 for --help,
// 2 for anything else).
struct UpdateBenchArgs {
  int updates = 0, rounds = 0, threads = 1;
  bool faster_kernel = false;
};
inline int parse_update_bench_args(int argc, char** argv, const char* program, UpdateBenchArgs* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--faster-blas-kernel") {
      a->faster_kernel = true;
    } else if (arg == "--updates" && i + 1 < argc) {
      a->updates = std::stoi(argv[++i]);
    } else if (arg == "--rounds" && i + 1 < argc) {
      a->rounds = std::stoi(argv[++i]);
    } else if (arg == "--threads" && i + 1 < argc) {
      a->threads = std::stoi(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: %s [--updates N] [--rounds R] [--threads T] [--faster-blas-kernel]\n",
                   program);
      return arg == "--help" || arg == "-h" ? 0 : 2;
    }
  }
  if (a->threads < 1 || a->updates < 1 || a->rounds < 1) {
    std::fprintf(stderr, "%s: --updates, --rounds and --threads must be positive\n", program);
    return 2;
  }
  return -1;
}

// An update benchmark's start: its command line, the BLAS kernel `train` and `transfer` use
// (the AVX-512 one only with --faster-blas-kernel, re-executing), the compute threads, and the
// JSON fields every figure carries (threads, BLAS backend, kernel and threads) in `context`.
// -1 to go on, else the exit code.
inline int start_update_bench(int argc, char** argv, const char* program, UpdateBenchArgs* a,
                              Json* context) {
  if (const int rc = parse_update_bench_args(argc, argv, program, a); rc >= 0) return rc;
  if (a->faster_kernel) reexec_with_faster_blas_kernel(argv);
  const int blas_threads = set_compute_threads(a->threads);
  *context = {{"threads", a->threads},
              {"intra_op_threads", intra_op_threads()},
              {"blas", blas_backend()},
              {"blas_core", blas_core()},
              {"blas_threads", blas_threads}};
  return -1;
}

}  // namespace qavatar_core::bench
