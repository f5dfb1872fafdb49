#include "qavatar_core/blas_backend.hpp"

#include <dlfcn.h>
#include <limits.h>
#include <malloc.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>

#include <ATen/Parallel.h>

namespace qavatar_core {

std::string blas_library_path() {
  void* symbol = ::dlsym(RTLD_DEFAULT, "sgemm_");
  if (symbol == nullptr) return "";
  Dl_info info;
  if (::dladdr(symbol, &info) == 0 || info.dli_fname == nullptr) return "";
  char resolved[PATH_MAX];
  if (::realpath(info.dli_fname, resolved) == nullptr) return info.dli_fname;
  return resolved;
}

std::string blas_backend() {
  const std::string path = blas_library_path();
  if (path.empty()) return "none";
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* name : {"openblas", "mkl", "blis", "atlas"}) {
    if (lower.find(name) != std::string::npos) return name;
  }
  // Debian's Netlib reference BLAS: /usr/lib/<triplet>/blas/libblas.so.3
  if (lower.find("/blas/libblas") != std::string::npos ||
      lower.find("refblas") != std::string::npos) {
    return "reference";
  }
  return path.substr(path.find_last_of('/') + 1);
}

std::string blas_core() {
  using CoreName = char* (*)();
  auto core = reinterpret_cast<CoreName>(::dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  if (core == nullptr) return "";
  const char* name = core();
  return name == nullptr ? "" : name;
}

void reexec_with_faster_blas_kernel(char** argv) {
  if (::getenv("OPENBLAS_CORETYPE") != nullptr) return;
  std::string core = blas_core();
  std::transform(core.begin(), core.end(), core.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (core != "haswell") return;
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512bw") ||
      !__builtin_cpu_supports("avx512dq") || !__builtin_cpu_supports("avx512vl")) {
    return;
  }
  ::setenv("OPENBLAS_CORETYPE", "SkylakeX", 1);
  ::execv("/proc/self/exe", argv);
  ::unsetenv("OPENBLAS_CORETYPE");  // exec failed: carry on as we are
}

bool tune_memory_allocator() {
  static const bool done = [] {
    // 32 MiB is glibc's upper limit for M_MMAP_THRESHOLD on 64-bit (larger values are
    // rejected, and any explicit setting turns the dynamic threshold off, leaving 128 KiB).
    const bool mmap_ok = ::mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1;
    const bool trim_ok = ::mallopt(M_TRIM_THRESHOLD, 1 << 30) == 1;
    return mmap_ok && trim_ok;
  }();
  return done;
}

int set_compute_threads(int threads) {
  at::set_num_threads(threads);
  using SetThreads = void (*)(int);
  using GetThreads = int (*)();
  auto set = reinterpret_cast<SetThreads>(::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  auto get = reinterpret_cast<GetThreads>(::dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  if (set == nullptr || get == nullptr) return -1;
  set(threads);
  return get();
}

}  // namespace qavatar_core
