// Geometry built on the CPU: boxes, placements, baked light, mesh preparation.
#include "render/triangle_batch.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wire::render {
namespace {

using engine::Vec3;

Vec3 normal_of(const std::vector<Vertex>& v, size_t tri) {
  const float* a = v[3 * tri].pos;
  const float* b = v[3 * tri + 1].pos;
  const float* c = v[3 * tri + 2].pos;
  const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return {u.y * w.z - u.z * w.y, u.z * w.x - u.x * w.z, u.x * w.y - u.y * w.x};
}

TEST(TriangleBatch, BoxIsTwelveOutwardTrianglesAtItsPlacement) {
  TriangleBatch b;
  b.box(Placement::yawed({10, 5, 1}, M_PI / 2), {2, 4, 2}, {100, 100, 100});
  ASSERT_EQ(b.vertex_count(), 36u);
  float lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
  for (const Vertex& v : b.vertices())
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v.pos[k]), hi[k] = std::max(hi[k], v.pos[k]);
  // Turned a quarter: 4 m along x, 2 m along y.
  EXPECT_NEAR(lo[0], 8, 1e-5);
  EXPECT_NEAR(hi[0], 12, 1e-5);
  EXPECT_NEAR(lo[1], 4, 1e-5);
  EXPECT_NEAR(hi[1], 6, 1e-5);
  EXPECT_NEAR(lo[2], 0, 1e-5);
  EXPECT_NEAR(hi[2], 2, 1e-5);
  // Every face points away from the centre (back faces can be culled).
  for (size_t t = 0; t < 12; ++t) {
    const Vec3 n = normal_of(b.vertices(), t);
    const float* p = b.vertices()[3 * t].pos;
    EXPECT_GT(n.x * (p[0] - 10) + n.y * (p[1] - 5) + n.z * (p[2] - 1), 0) << "triangle " << t;
  }
  TriangleBatch open;
  open.box(Placement::yawed({0, 0, 0}, 0), {1, 1, 1}, {1, 1, 1}, false);
  EXPECT_EQ(open.vertex_count(), 30u);
}

TEST(TriangleBatch, LightIsBakedByFacingAndEmissiveIsNot) {
  const Rgba c{100, 100, 100};
  const Rgba top = lit_colour(c, {0, 0, 1}, false);
  const Rgba under = lit_colour(c, {0, 0, -1}, false);
  const Rgba under_two_sided = lit_colour(c, {0, 0, -1}, true);
  EXPECT_GT(top.r, under.r);
  EXPECT_EQ(under.r, 42);  // ambient only
  EXPECT_EQ(under_two_sided.r, top.r);
  EXPECT_EQ(lit_colour({250, 250, 250}, {0, 0, 1}, false).r, 255);  // saturates, never wraps

  TriangleBatch fire(Shading::emissive);
  fire.floor_rect({0, 0}, {1, 1}, 0.01, {255, 120, 10});
  ASSERT_EQ(fire.vertex_count(), 6u);
  EXPECT_EQ(fire.vertices()[0].colour[0], 255);
  EXPECT_EQ(fire.vertices()[0].colour[1], 120);
  EXPECT_GT(normal_of(fire.vertices(), 0).z, 0) << "floor quads face up";
}

TEST(TriangleBatch, MeshesAreRecentredAndTurnedOutward) {
  // A 2 x 2 x 1 box standing at (5, 5, 3), wound inward.
  engine::TriMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({5.0 + (i & 1 ? 1 : -1), 5.0 + (i & 2 ? 1 : -1), 3.0 + (i & 4 ? 1 : 0)});
  const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[2], q[1]});  // reversed: inward
    m.triangles.push_back({q[0], q[3], q[2]});
  }
  m.min = {4, 4, 3};
  m.max = {6, 6, 4};
  LocalMesh local;
  ASSERT_TRUE(make_local_mesh(m, local));
  EXPECT_TRUE(local.closed);
  EXPECT_NEAR(local.extent.x, 2, 1e-12);
  EXPECT_NEAR(local.extent.z, 1, 1e-12);
  TriangleBatch b;
  b.mesh(local, Placement::yawed({0, 0, 0}, 0), {1, 1, 1});
  for (size_t t = 0; t < 12; ++t) {
    const Vec3 n = normal_of(b.vertices(), t);
    const float* p = b.vertices()[3 * t].pos;
    EXPECT_GT(n.x * p[0] + n.y * p[1] + n.z * (p[2] - 0.5), 0) << "triangle " << t;
    EXPECT_GE(p[2], 0);  // lowest point at z = 0
  }
  // Open meshes are kept (drawn two-sided), broken ones refused.
  engine::TriMesh sheet = m;
  sheet.triangles.resize(10);
  ASSERT_TRUE(make_local_mesh(sheet, local));
  EXPECT_FALSE(local.closed);
  engine::TriMesh bad = m;
  bad.triangles[3][1] = 99;
  EXPECT_FALSE(make_local_mesh(bad, local));
  engine::TriMesh flat = m;
  flat.max.z = flat.min.z;
  EXPECT_FALSE(make_local_mesh(flat, local));
  EXPECT_FALSE(make_local_mesh(engine::TriMesh{}, local));
}

}  // namespace
}  // namespace wire::render
