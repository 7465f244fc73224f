// What LibTorch runs on here: its version, threads and the BLAS it calls.
#pragma once

#include <string>

namespace wire::learning {

struct TorchInfo {
  std::string torch_version;
  std::string blas;          // "OpenBLAS 0.3.21 ..." or "reference BLAS (generic)"
  std::string blas_library;  // the shared library that provides sgemm_
  bool optimised_blas = false;
  int threads = 0;           // intra-op threads
};

TorchInfo torch_info();

// Sets LibTorch's intra-op threads and, when the BLAS is OpenBLAS, its
// threads to `threads` (on 2 cores one BLAS thread beat two by 3-4x for
// these small networks: set both, never leave them to the defaults).
void configure_threads(int threads);

}  // namespace wire::learning
