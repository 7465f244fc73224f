// The occupancy raster and its clearance field against hand-worked cases.
#include "engine/layout/raster.hpp"

#include <gtest/gtest.h>

namespace wire::engine {
namespace {

Solid box_solid(Vec2 centre, Vec2 size, double yaw_deg = 0) {
  Solid s;
  s.hull = oriented_rect(centre, size, deg_to_rad(yaw_deg));
  s.height = 1;
  return s;
}

TEST(Raster, GridShape) {
  const OccupancyRaster r = rasterise({10, 5.1}, 0.5, {});
  EXPECT_EQ(r.grid.nx, 20);
  EXPECT_EQ(r.grid.ny, 11);
  int x, y;
  EXPECT_TRUE(r.grid.cell_of({9.99, 0.01}, x, y));
  EXPECT_EQ(x, 19);
  EXPECT_EQ(y, 0);
  EXPECT_FALSE(r.grid.cell_of({10.01, 1}, x, y));
}

TEST(Raster, AlignedBoxCoversExactlyItsCells) {
  // [2, 4] x [1, 2] on a 0.5 m grid: 4 x 2 cells, none outside.
  const OccupancyRaster r = rasterise({10, 5}, 0.5, {box_solid({3, 1.5}, {2, 1})});
  int n = 0;
  for (size_t i = 0; i < r.grid.size(); ++i) n += r.solid(i);
  EXPECT_EQ(n, 8);
  EXPECT_TRUE(r.solid(r.grid.index(4, 2)));
  EXPECT_FALSE(r.solid(r.grid.index(8, 2)));  // x in [4, 4.5): touches only
}

TEST(Raster, OffGridBoxCoversEveryCellItOverlaps) {
  const OccupancyRaster r = rasterise({10, 5}, 0.5, {box_solid({3.1, 1.6}, {2, 1})});
  int n = 0;
  for (size_t i = 0; i < r.grid.size(); ++i) n += r.solid(i);
  EXPECT_EQ(n, 5 * 3);
}

TEST(Raster, ClearanceIsTheDistanceToTheNearestWallOrSolid) {
  // A free 10 x 6 floor: clearance is the distance to the nearest edge.
  const OccupancyRaster r = rasterise({10, 6}, 0.25, {});
  EXPECT_NEAR(r.clearance[r.grid.index(0, 10)], 0.125, 1e-6);
  EXPECT_NEAR(r.clearance[r.grid.index(20, 11)], 2.875, 1e-6);  // centre (5.125, 2.875)
  // A wall across x in [4, 5]: a cell centre at x = 6.125 is 1.125 m from it.
  const OccupancyRaster w = rasterise({10, 6}, 0.25, {box_solid({4.5, 3}, {1, 6})});
  EXPECT_NEAR(w.clearance[w.grid.index(24, 12)], 1.125, 1e-6);
  EXPECT_EQ(w.clearance[w.grid.index(17, 12)], 0.0f);
}

TEST(Raster, DiagonalClearanceIsNearTheTrueDistance) {
  // Distance from a cell centre to a square pillar's corner, against the exact value.
  const OccupancyRaster r = rasterise({20, 20}, 0.25, {box_solid({10, 10}, {1, 1})});
  const size_t i = r.grid.index(48, 48);  // centre (12.125, 12.125), corner at (10.5, 10.5)
  const double exact = std::hypot(12.125 - 10.5, 12.125 - 10.5);
  EXPECT_NEAR(r.clearance[i], exact, 0.25 * 0.21 + 1e-6);
}

TEST(Raster, MeshTrianglesRasteriseTheirOwnShape) {
  // An L made of two triangles pairs: the notch stays free.
  Solid s;
  s.triangles = {{Vec2{0, 0}, Vec2{4, 0}, Vec2{4, 1}}, {Vec2{0, 0}, Vec2{4, 1}, Vec2{0, 1}},
                 {Vec2{0, 1}, Vec2{1, 1}, Vec2{1, 4}}, {Vec2{0, 1}, Vec2{1, 4}, Vec2{0, 4}}};
  s.hull = convex_hull({{0, 0}, {4, 0}, {4, 1}, {1, 4}, {0, 4}});
  const OccupancyRaster r = rasterise({6, 6}, 0.5, {s});
  EXPECT_TRUE(r.solid(r.grid.index(7, 1)));
  EXPECT_TRUE(r.solid(r.grid.index(1, 7)));
  EXPECT_FALSE(r.solid(r.grid.index(3, 3)));  // inside the hull, outside the L
}

TEST(Raster, FreeMaskInflatesByHalfWidth) {
  const OccupancyRaster r = rasterise({10, 6}, 0.25, {box_solid({4.5, 3}, {1, 6})});
  const auto m = free_mask(r, 0.5);
  EXPECT_FALSE(m[r.grid.index(21, 12)]);  // centre x 5.375: 0.375 from the wall
  EXPECT_TRUE(m[r.grid.index(22, 12)]);   // 0.625
  EXPECT_FALSE(m[r.grid.index(1, 12)]);   // 0.375 from the floor's edge
}

}  // namespace
}  // namespace wire::engine
