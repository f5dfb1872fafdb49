#pragma once

// Which BLAS LibTorch's CPU matmuls actually call in this process. Debian's LibTorch calls
// the generic libblas.so.3, which the alternatives system points at OpenBLAS or at the slow
// reference BLAS; build info (torch::show_config) cannot tell them apart, so this resolves
// `sgemm_` the way the dynamic linker does for libtorch and names the library that defines it.
#include <functional>
#include <string>

namespace qavatar_core {

// "openblas", "mkl", "blis", "atlas", "reference" (Netlib), or the library's file name when
// unknown; "none" when no sgemm_ is loaded.
std::string blas_backend();
// Resolved path of the library that provides sgemm_ ("" when none).
std::string blas_library_path();

// OpenBLAS's kernel family in use ("Haswell", "SkylakeX", "Zen", ...); "" when the BLAS is not
// OpenBLAS.
std::string blas_core();

// Debian 12's OpenBLAS 0.3.21 takes AMD Zen 4 for Haswell and runs its AVX2 sgemm at about
// half the speed of its AVX-512 ("SkylakeX") kernel on the same CPU (measured 383 vs 191 us
// for a 256x256x256 sgemm). OpenBLAS reads OPENBLAS_CORETYPE only when it is loaded, so: when
// OPENBLAS_CORETYPE is unset, this process's OpenBLAS runs the Haswell kernels and the CPU has
// AVX-512 F/BW/DQ/VL, this sets OPENBLAS_CORETYPE=SkylakeX and re-executes the program
// (/proc/self/exe, same argv and environment). Returns (doing nothing) otherwise, or when
// exec fails. Call first thing in main(), before threads exist.
void reexec_with_faster_blas_kernel(char** argv);

// The process's compute threads: `threads` cores for its matmuls and its own parallel work.
// With OpenBLAS's pthread build (Debian's default), the GEMMs get `threads` BLAS threads and
// LibTorch's intra-op (OpenMP) pool stays at 1: the two pools spin against each other
// otherwise (libgomp's idle workers busy-wait without yielding and take the core OpenBLAS's
// worker needs: a SAC update measured 29.9 ms with 2 + 2 threads against 7.5 ms with 1 + 1).
// With an OpenMP OpenBLAS (one pool for both) or another BLAS, LibTorch gets `threads` too.
// Returns the BLAS thread count now in effect (-1 when the BLAS has no such control).
int set_compute_threads(int threads);
// The `threads` last given to set_compute_threads (1 before): how many workers the process's
// own embarrassingly parallel passes (the α estimate) may use.
int compute_threads();
// LibTorch's intra-op threads as set_compute_threads chose them, for the log line.
int intra_op_threads();
// The BLAS's own threads only, for a scope (compute_threads() unchanged): where the matmuls
// are too small to split, the BLAS stays at 1 and the other cores do parallel work of ours.
class BlasThreadsScope {
 public:
  explicit BlasThreadsScope(int threads);
  ~BlasThreadsScope();
  BlasThreadsScope(const BlasThreadsScope&) = delete;
  BlasThreadsScope& operator=(const BlasThreadsScope&) = delete;

 private:
  int before_;  // -1: no BLAS control, nothing to restore
};

// Runs fn(0) ... fn(parts - 1), part 0 on the calling thread and the others on worker threads
// kept for the process (made on first use), with the BLAS at one thread meanwhile (each part
// is one core's work); rethrows the first exception after all have finished. `parts` <= 1
// runs fn(0) here. One caller at a time (others wait).
void run_parts(int parts, const std::function<void(int)>& fn);

// Makes glibc malloc keep freed memory instead of returning it to the kernel (raises
// M_MMAP_THRESHOLD to 32 MiB, glibc's maximum, and M_TRIM_THRESHOLD to 1 GiB). LibTorch on CPU has
// no caching allocator: every activation of a 256-wide batch is a fresh 0.25-0.5 MiB block, which
// glibc otherwise mmaps/trims each time, so each SAC update page-faults its whole working set
// (measured: 1.5 ms instead of 13 us for one ReLU over [2, 256, 256] in this VM). Process-wide;
// idempotent; Sac's constructor calls it. Returns whether glibc accepted both settings.
bool tune_memory_allocator();

}  // namespace qavatar_core
