#include "engine/policy/hungarian.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "engine/base/rng.hpp"

namespace wire::engine {
namespace {

double cost_of(const std::vector<std::vector<double>>& c, const std::vector<int>& a) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += c[i][a[i]];
  return s;
}

TEST(Hungarian, MatchesBruteForce) {
  Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 4, m = n + trial % 3;
    std::vector<std::vector<double>> c(n, std::vector<double>(m));
    for (auto& row : c)
      for (double& v : row) v = std::floor(rng.uniform(0, 20));
    const std::vector<int> got = hungarian(c);
    std::vector<int> cols(m);
    std::iota(cols.begin(), cols.end(), 0);
    double best = 1e300;
    do {
      best = std::min(best, cost_of(c, std::vector<int>(cols.begin(), cols.begin() + n)));
    } while (std::next_permutation(cols.begin(), cols.end()));
    std::vector<int> sorted = got;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end()) << "a column used twice";
    EXPECT_DOUBLE_EQ(cost_of(c, got), best);
  }
}

}  // namespace
}  // namespace wire::engine
