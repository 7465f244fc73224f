#include "learning/torch_info.hpp"

#include <ATen/Parallel.h>
#include <dlfcn.h>
#include <torch/version.h>

#include <climits>
#include <cstdlib>

namespace wire::learning {

TorchInfo torch_info() {
  TorchInfo info;
  info.torch_version = TORCH_VERSION;
  info.threads = at::get_num_threads();
  // Debian's LibTorch calls whatever libblas.so.3 the alternatives system
  // points at; ask the loaded library itself.
  if (void* sgemm = ::dlsym(RTLD_DEFAULT, "sgemm_")) {
    Dl_info dl{};
    if (::dladdr(sgemm, &dl) && dl.dli_fname) {
      char real[PATH_MAX];
      info.blas_library = ::realpath(dl.dli_fname, real) ? real : dl.dli_fname;
    }
  }
  using ConfigFn = char* (*)();
  if (auto cfg = reinterpret_cast<ConfigFn>(::dlsym(RTLD_DEFAULT, "openblas_get_config"))) {
    info.blas = std::string("OpenBLAS (") + cfg() + ")";
    info.optimised_blas = true;
  } else if (::dlsym(RTLD_DEFAULT, "mkl_get_version_string")) {
    info.blas = "Intel MKL";
    info.optimised_blas = true;
  } else if (::dlsym(RTLD_DEFAULT, "bli_info_get_version_str")) {
    info.blas = "BLIS";
    info.optimised_blas = true;
  } else {
    info.blas = "reference BLAS (generic): install libopenblas0-pthread for 5-10x faster training";
  }
  return info;
}

void configure_threads(int threads) {
  at::set_num_threads(threads);
  using SetFn = void (*)(int);
  if (auto set = reinterpret_cast<SetFn>(::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(threads);
}

}  // namespace wire::learning
