#include "engine/base/rng.hpp"

#include <gtest/gtest.h>

namespace wire::engine {
namespace {

TEST(Rng, SameSeedSameSequenceAndKnownFirstValue) {
  Rng a(42), b(42), c(43);
  const uint64_t first = a.next();
  EXPECT_EQ(first, b.next());
  EXPECT_NE(first, c.next());
  // Pinned: a change of algorithm would silently change every episode.
  Rng d(0);
  EXPECT_EQ(d.next(), 11091344671253066420ull);
}

TEST(Rng, UniformIntCoversItsRangeEvenly) {
  Rng r(7);
  std::vector<int> hits(6, 0);
  for (int i = 0; i < 60000; ++i) {
    const int64_t v = r.uniform_int(1, 6);
    ASSERT_GE(v, 1);
    ASSERT_LE(v, 6);
    ++hits[v - 1];
  }
  for (int h : hits) EXPECT_NEAR(h, 10000, 400);
}

TEST(Rng, CategoricalFollowsWeights) {
  Rng r(9);
  const double w[3] = {1, 2, 0};
  int n[3] = {0, 0, 0};
  for (int i = 0; i < 30000; ++i) ++n[r.categorical(w, 3)];
  EXPECT_EQ(n[2], 0);
  EXPECT_NEAR(n[1] / 30000.0, 2.0 / 3.0, 0.02);
}

TEST(Rng, UniformAndNormalMoments) {
  Rng r(11);
  double s = 0, s2 = 0;
  for (int i = 0; i < 100000; ++i) {
    const double x = r.normal();
    s += x;
    s2 += x * x;
    const double u = r.uniform(2, 3);
    ASSERT_GE(u, 2);
    ASSERT_LT(u, 3);
  }
  EXPECT_NEAR(s / 1e5, 0, 0.02);
  EXPECT_NEAR(s2 / 1e5, 1, 0.02);
}

}  // namespace
}  // namespace wire::engine
