#include "engine/layout/skeleton.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/base/rng.hpp"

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

namespace wire::engine {
namespace {

// Zhang-Suen as the textbook writes it: every set cell examined in every
// pass. The thinning wire uses looks only where the last passes changed
// something; it must give the same cells.
void thin_by_full_sweeps(const Grid& g, std::vector<uint8_t>& m) {
  const int dx[8] = {0, 1, 1, 1, 0, -1, -1, -1}, dy[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  for (bool changed = true; changed;) {
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<size_t> kill;
      for (size_t i = 0; i < m.size(); ++i) {
        if (!m[i]) continue;
        uint8_t p[8];
        int b = 0, a = 0;
        for (int k = 0; k < 8; ++k) {
          const int x = g.cx(i) + dx[k], y = g.cy(i) + dy[k];
          b += p[k] = g.inside(x, y) ? m[g.index(x, y)] : 0;
        }
        for (int k = 0; k < 8; ++k) a += !p[k] && p[(k + 1) % 8];
        const bool keep = pass == 0 ? (p[0] && p[2] && p[4]) || (p[2] && p[4] && p[6])
                                    : (p[0] && p[2] && p[6]) || (p[0] && p[4] && p[6]);
        if (b >= 2 && b <= 6 && a == 1 && !keep) kill.push_back(i);
      }
      for (size_t i : kill) m[i] = 0;
      changed |= !kill.empty();
    }
  }
}

TEST(Skeleton, ThinningOnlyWhereThingsChangedIsTheFullSweep) {
  Rng rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    Grid g;
    g.nx = static_cast<int>(rng.uniform_int(5, 90));
    g.ny = static_cast<int>(rng.uniform_int(5, 90));
    // Rooms, corridors and pillars: random rectangles carved out and put back.
    std::vector<uint8_t> m(g.size(), 0);
    for (int r = 0; r < 12; ++r) {
      const int x0 = static_cast<int>(rng.uniform_int(0, g.nx - 1)), y0 = static_cast<int>(rng.uniform_int(0, g.ny - 1));
      const int w = static_cast<int>(rng.uniform_int(1, 40)), h = static_cast<int>(rng.uniform_int(1, 40));
      const uint8_t v = r % 4 == 3 ? 0 : 1;
      for (int y = y0; y < std::min(g.ny, y0 + h); ++y)
        for (int x = x0; x < std::min(g.nx, x0 + w); ++x) m[g.index(x, y)] = v;
    }
    std::vector<uint8_t> fast = m, reference = m;
    zhang_suen_thin(g, fast);
    thin_by_full_sweeps(g, reference);
    ASSERT_EQ(fast, reference) << "trial " << trial << " (" << g.nx << " x " << g.ny << ")";
  }
}

}  // namespace
}  // namespace wire::engine
