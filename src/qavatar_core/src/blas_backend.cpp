#include "qavatar_core/blas_backend.hpp"

#include <dlfcn.h>
#include <limits.h>
#include <malloc.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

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

namespace {

int g_compute_threads = 1;

using SetThreads = void (*)(int);
using GetThreads = int (*)();

SetThreads blas_set_threads() {
  return reinterpret_cast<SetThreads>(::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
}

GetThreads blas_get_threads() {
  return reinterpret_cast<GetThreads>(::dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
}

// OpenBLAS's openblas_get_parallel(): 0 sequential, 1 pthreads, 2 OpenMP; -1 not OpenBLAS.
int blas_parallel_mode() {
  auto mode = reinterpret_cast<GetThreads>(::dlsym(RTLD_DEFAULT, "openblas_get_parallel"));
  return mode == nullptr ? -1 : mode();
}

}  // namespace

int set_compute_threads(int threads) {
  threads = std::max(1, threads);
  g_compute_threads = threads;
  at::set_num_threads(blas_parallel_mode() == 1 ? 1 : threads);
  SetThreads set = blas_set_threads();
  GetThreads get = blas_get_threads();
  if (set == nullptr || get == nullptr) return -1;
  set(threads);
  return get();
}

int compute_threads() { return g_compute_threads; }

BlasThreadsScope::BlasThreadsScope(int threads) : before_(-1) {
  SetThreads set = blas_set_threads();
  GetThreads get = blas_get_threads();
  if (set == nullptr || get == nullptr) return;
  before_ = get();
  if (before_ != threads) set(std::max(1, threads));
}

BlasThreadsScope::~BlasThreadsScope() {
  GetThreads get = blas_get_threads();
  if (before_ > 0 && get != nullptr && get() != before_) blas_set_threads()(before_);
}

int intra_op_threads() { return at::get_num_threads(); }

namespace {

// Threads kept for run_parts (a thread made per call costs more than a short part: the
// mapping update beside the critic step is ~5 ms). Part i > 0 runs on worker i - 1.
class PartWorkers {
 public:
  ~PartWorkers() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  // Runs fn(1) ... fn(parts - 1) on the workers while the caller runs fn(0); returns when all
  // are done. One caller at a time.
  void run(int parts, const std::function<void(int)>& fn) {
    std::lock_guard<std::mutex> one_caller(caller_);
    std::unique_lock<std::mutex> lock(mutex_);
    while (static_cast<int>(threads_.size()) < parts - 1) {
      const int index = static_cast<int>(threads_.size()) + 1;
      threads_.emplace_back([this, index] { work(index); });
    }
    job_ = &fn;
    parts_ = parts;
    pending_ = parts - 1;
    ++generation_;
    lock.unlock();
    wake_.notify_all();
    fn(0);
    lock.lock();
    done_.wait(lock, [this] { return pending_ == 0; });
    job_ = nullptr;
  }

 private:
  void work(int index) {
    uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (index >= parts_) continue;
      const std::function<void(int)>* job = job_;
      lock.unlock();
      (*job)(index);
      lock.lock();
      if (--pending_ == 0) done_.notify_one();
    }
  }

  std::mutex caller_, mutex_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> threads_;
  const std::function<void(int)>* job_ = nullptr;
  int parts_ = 0, pending_ = 0;
  uint64_t generation_ = 0;
  bool stop_ = false;
};

}  // namespace

void run_parts(int parts, const std::function<void(int)>& fn) {
  if (parts <= 1) {
    fn(0);
    return;
  }
  const BlasThreadsScope one_each(1);
  std::vector<std::exception_ptr> errors(static_cast<size_t>(parts));
  const std::function<void(int)> part = [&](int i) {
    try {
      fn(i);
    } catch (...) {
      errors[static_cast<size_t>(i)] = std::current_exception();
    }
  };
  static PartWorkers workers;
  workers.run(parts, part);
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace qavatar_core
