#include "engine/layout/skeleton.hpp"

#include <gtest/gtest.h>

namespace wire::engine {
namespace {

Grid grid(int nx, int ny) { return {nx, ny, 0.25}; }

std::vector<uint8_t> rect_mask(const Grid& g, int x0, int y0, int x1, int y1) {
  std::vector<uint8_t> m(g.size(), 0);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) m[g.index(x, y)] = 1;
  return m;
}

std::vector<float> depth_of(const Grid& g, const std::vector<uint8_t>& m) {
  std::vector<float> d(m.size(), 0.f);
  for (size_t i = 0; i < m.size(); ++i) d[i] = m[i] ? 0.5f : 0.f;
  (void)g;
  return d;
}

TEST(Skeleton, CorridorThinsToItsCentreLine) {
  const Grid g = grid(60, 12);
  const auto m = rect_mask(g, 2, 3, 57, 9);  // 7 cells wide
  const auto sk = skeletonise(g, m, depth_of(g, m));
  int cells = 0;
  for (size_t i = 0; i < sk.size(); ++i) {
    if (!sk[i]) continue;
    ++cells;
    EXPECT_TRUE(m[i]);
    EXPECT_EQ(g.cy(i), 6) << "off the centre line at x=" << g.cx(i);
  }
  EXPECT_GT(cells, 40);
  size_t nb[8];
  int ends = 0;
  for (size_t i = 0; i < sk.size(); ++i)
    if (sk[i] && skeleton_neighbours(g, sk, i, nb) == 1) ++ends;
  EXPECT_EQ(ends, 2);
}

TEST(Skeleton, ConnectedAndNeverEmpty) {
  const Grid g = grid(6, 6);
  const auto m = rect_mask(g, 2, 2, 3, 3);  // a 2x2 block thins to nothing without repair
  const auto sk = skeletonise(g, m, depth_of(g, m));
  int n = 0;
  for (uint8_t v : sk) n += v;
  EXPECT_GE(n, 1);
}

TEST(Skeleton, StaircaseHasNoFalseJunctions) {
  const Grid g = grid(5, 5);
  std::vector<uint8_t> s(g.size(), 0);
  s[g.index(0, 0)] = s[g.index(1, 0)] = s[g.index(1, 1)] = s[g.index(2, 1)] = s[g.index(2, 2)] = 1;
  size_t nb[8];
  EXPECT_EQ(skeleton_neighbours(g, s, g.index(1, 0), nb), 2);
  EXPECT_EQ(skeleton_neighbours(g, s, g.index(1, 1), nb), 2);
  EXPECT_EQ(skeleton_neighbours(g, s, g.index(0, 0), nb), 1);
}

}  // namespace
}  // namespace wire::engine
