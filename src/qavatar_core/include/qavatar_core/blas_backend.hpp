#pragma once

// Which BLAS LibTorch's CPU matmuls actually call in this process. Debian's LibTorch calls
// the generic libblas.so.3, which the alternatives system points at OpenBLAS or at the slow
// reference BLAS; build info (torch::show_config) cannot tell them apart, so this resolves
// `sgemm_` the way the dynamic linker does for libtorch and names the library that defines it.
#include <string>

namespace qavatar_core {

// "openblas", "mkl", "blis", "atlas", "reference" (Netlib), or the library's file name when
// unknown; "none" when no sgemm_ is loaded.
std::string blas_backend();
// Resolved path of the library that provides sgemm_ ("" when none).
std::string blas_library_path();

// Sets LibTorch's intra-op threads AND the BLAS library's own pool (OpenBLAS keeps a pthread
// pool that torch::set_num_threads does not touch; left alone it spins on every core and
// slows small matmuls down). Returns the BLAS thread count now in effect (-1 when the BLAS
// has no such control).
int set_compute_threads(int threads);

}  // namespace qavatar_core
