#include "learning/torch_info.hpp"

#include <gtest/gtest.h>

namespace wire::learning {
namespace {

TEST(TorchInfo, NamesVersionAndBlas) {
  const TorchInfo t = torch_info();
  EXPECT_FALSE(t.torch_version.empty());
  EXPECT_FALSE(t.blas.empty());
  EXPECT_FALSE(t.blas_library.empty()) << "no library provides sgemm_";
  EXPECT_GE(t.threads, 1);
  // The project's setup installs OpenBLAS; the reference BLAS makes training 5-10x slower.
  EXPECT_TRUE(t.optimised_blas) << t.blas;
}

}  // namespace
}  // namespace wire::learning
