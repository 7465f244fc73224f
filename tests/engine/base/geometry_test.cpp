#include "engine/base/geometry.hpp"

#include <gtest/gtest.h>

#include "engine/base/rng.hpp"

namespace wire::engine {
namespace {

TEST(Geometry, OrientedRectCorners) {
  const ConvexPolygon r = oriented_rect({1, 2}, {2, 1}, deg_to_rad(90));
  const Aabb2 b = r.bounds();
  EXPECT_NEAR(b.min.x, 0.5, 1e-12);
  EXPECT_NEAR(b.max.x, 1.5, 1e-12);
  EXPECT_NEAR(b.min.y, 1.0, 1e-12);
  EXPECT_NEAR(b.max.y, 3.0, 1e-12);
  EXPECT_TRUE(r.contains({1, 2.9}));
  EXPECT_FALSE(r.contains({1.6, 2}));
}

TEST(Geometry, PenetrationOfBoxes) {
  const ConvexPolygon a = oriented_rect({0, 0}, {2, 2}, 0);
  EXPECT_NEAR(penetration(a, oriented_rect({1.5, 0}, {2, 2}, 0)), 0.5, 1e-12);
  EXPECT_NEAR(penetration(a, oriented_rect({2, 0}, {2, 2}, 0)), 0.0, 1e-12);  // touching
  EXPECT_LT(penetration(a, oriented_rect({3, 0}, {2, 2}, 0)), 0);
  // A diamond whose corner pokes 0.1 into the box along the diagonal axis.
  const double h = std::sqrt(0.5);
  const ConvexPolygon d = oriented_rect({1 + h - 0.1, 0}, {1, 1}, deg_to_rad(45));
  EXPECT_NEAR(penetration(a, d), 0.1, 1e-9);
}

// The early-out test agrees with the depth it stands for, on rectangles
// against hulls of every kind: apart, touching, overlapping, inside.
TEST(Geometry, RectPenetratesIsPenetrationAboveTheDepth) {
  Rng rng(11);
  int yes = 0, no = 0;
  for (int k = 0; k < 4000; ++k) {
    std::vector<Vec2> pts;
    const int n = static_cast<int>(rng.uniform_int(3, 12));
    for (int i = 0; i < n; ++i) pts.push_back({rng.uniform(-1, 1), rng.uniform(-1, 1)});
    const ConvexPolygon hull = convex_hull(pts);
    const Vec2 c{rng.uniform(-2, 2), rng.uniform(-2, 2)}, size{rng.uniform(0.1, 2), rng.uniform(0.1, 2)};
    const double yaw = rng.uniform(-3.2, 3.2), depth = rng.uniform(-0.2, 0.2);
    const bool want = rect_penetration(c, size, yaw, hull) > depth;
    ASSERT_EQ(rect_penetrates(c, size, yaw, hull, depth), want) << "case " << k;
    (want ? yes : no) += 1;
  }
  EXPECT_GT(yes, 500);
  EXPECT_GT(no, 500);
}

TEST(Geometry, FartherAndCloserThanAnswerAsTheDistanceDoes) {
  Rng rng(5);
  int near_r = 0;
  for (int k = 0; k < 200000; ++k) {
    const Vec2 a{rng.uniform(-50, 50), rng.uniform(-50, 50)};
    const double r = k % 2 ? rng.uniform(0, 3) : static_cast<double>(k % 7);
    // Half the pairs at r apart, as nearly as rounding lets them be.
    const double yaw = rng.uniform(0, 6.3), at = k % 4 < 2 ? r : rng.uniform(0, 2 * r + 1);
    const Vec2 b = a + Vec2{at * std::cos(yaw), at * std::sin(yaw)};
    const double d = distance(a, b);
    near_r += std::abs(d - r) < 1e-12 * std::max(1.0, r);
    ASSERT_EQ(farther_than(a, b, r), d > r) << k;
    ASSERT_EQ(closer_than(a, b, r), d < r) << k;
  }
  EXPECT_GT(near_r, 50000);  // the slow path was taken
  EXPECT_FALSE(farther_than({1, 1}, {1, 1}, 0));
  EXPECT_FALSE(closer_than({1, 1}, {1, 1}, 0));
  EXPECT_FALSE(farther_than({0, 0}, {3, 4}, 5));
  EXPECT_FALSE(closer_than({0, 0}, {3, 4}, 5));
}

TEST(Geometry, RectDistanceByHand) {
  const Vec2 agv{0.9, 0.7};
  // Nose to tail on one line, 0.3 m apart; side by side, 0.2 m apart.
  EXPECT_NEAR(rect_distance({0, 0}, agv, 0, {1.2, 0}, agv, 0), 0.3, 1e-12);
  EXPECT_NEAR(rect_distance({0, 0}, agv, 0, {0.3, 0.9}, agv, M_PI), 0.2, 1e-12);
  EXPECT_EQ(rect_distance({0, 0}, agv, 0, {0.5, 0.2}, agv, 0.3), 0.0);  // overlapping
  // A unit square turned 45 degrees, its corner 0.1 m off the other's face:
  // centre at 0.5 + 0.1 + sqrt(0.5).
  EXPECT_NEAR(rect_distance({0, 0}, {1, 1}, 0, {0.6 + std::sqrt(0.5), 0.3}, {1, 1}, M_PI / 4), 0.1, 1e-12);
  // A segment (no width) and a point (no extent) 0.25 m beyond its end.
  EXPECT_NEAR(rect_distance({0, 0}, {2, 0}, 0, {1.25, 0}, {0, 0}, 0), 0.25, 1e-12);
  EXPECT_NEAR(rect_distance({0, 0}, {2, 0}, M_PI / 2, {0.3, 0.4}, {0, 0}, 0), 0.3, 1e-12);
}

TEST(Geometry, ConvexHullDropsInteriorAndCollinearPoints) {
  const ConvexPolygon h = convex_hull({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}, {0, 1}});
  ASSERT_EQ(h.points.size(), 4u);
  EXPECT_TRUE(h.contains({1, 1}));
}

TEST(Geometry, TriangleOverBox) {
  const Aabb2 box{{0, 0}, {1, 1}};
  EXPECT_TRUE(triangle_overlaps_box({Vec2{0.5, 0.5}, Vec2{3, 0.5}, Vec2{0.5, 3}}, box, 1e-9));
  EXPECT_FALSE(triangle_overlaps_box({Vec2{1.2, 1.2}, Vec2{3, 1.2}, Vec2{1.2, 3}}, box, 1e-9));
  // Diagonal edge passing the box's corner outside.
  EXPECT_FALSE(triangle_overlaps_box({Vec2{1.5, 0}, Vec2{3, 0}, Vec2{3, 3}}, box, 1e-9));
  // A vertical wall seen from above is a segment; it still blocks what it crosses.
  EXPECT_TRUE(triangle_overlaps_box({Vec2{-1, 0.5}, Vec2{2, 0.5}, Vec2{2, 0.5}}, box, 1e-9));
}

}  // namespace
}  // namespace wire::engine
