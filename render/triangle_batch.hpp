// Triangles in world space with a colour per vertex, built on the CPU and
// drawn in one call: the whole scene is a handful of batches. Lighting is
// directional and view-independent, so it is baked into the colours here and
// the GPU side draws unlit (on llvmpipe every vertex and triangle costs the
// calling thread; light baked once is light not computed every frame).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/base/geometry.hpp"
#include "engine/scenario/mesh.hpp"

namespace wire::render {

struct Rgba {
  uint8_t r = 0, g = 0, b = 0, a = 255;
};

struct Vertex {
  float pos[3];
  uint8_t colour[4];
};
static_assert(sizeof(Vertex) == 16);

// How a triangle's colour is lit: a sun and a fill light over an ambient
// term, one-sided for closed outward-wound solids, two-sided for meshes of
// unknown winding; emissive colours (fire, glows) are not lit.
enum class Shading : uint8_t { lit, lit_two_sided, emissive };
Rgba lit_colour(Rgba c, engine::Vec3 unit_normal, bool two_sided);

// A rigid placement with a scale: p' = pos + R (scale * p).
struct Placement {
  engine::Vec3 pos;
  std::array<double, 4> rot{0, 0, 0, 1};  // quaternion x, y, z, w
  engine::Vec3 scale{1, 1, 1};

  static Placement yawed(engine::Vec3 pos, double yaw_rad, engine::Vec3 scale = {1, 1, 1});
  engine::Vec3 apply(engine::Vec3 p) const;
  engine::Vec3 rotate(engine::Vec3 v) const;  // without scale or translation
};

// A mesh ready to be placed: triangles as a flat list of corners, moved so the
// footprint's centre is at the origin and the lowest point at z = 0 (the
// scenario format's placement), with its extent.
struct LocalMesh {
  std::vector<engine::Vec3> corners;  // 3 per triangle
  engine::Vec3 extent;
  // Closed and consistently wound, turned outward: back faces can be culled.
  bool closed = false;
};

// The unit cube centred on the origin as a LocalMesh-like corner list.
const std::vector<engine::Vec3>& unit_box_corners();

class TriangleBatch {
 public:
  explicit TriangleBatch(Shading shading = Shading::lit) : shading_(shading) {}
  void set_shading(Shading s) { shading_ = s; }
  void clear() { v_.clear(); }
  size_t vertex_count() const { return v_.size(); }
  const std::vector<Vertex>& vertices() const { return v_; }

  void triangle(engine::Vec3 a, engine::Vec3 b, engine::Vec3 c, Rgba col) { triangle(a, b, c, col, col, col); }
  // Colours per corner, blended across the triangle (glows that fade out).
  void triangle(engine::Vec3 a, engine::Vec3 b, engine::Vec3 c, Rgba ca, Rgba cb, Rgba cc);
  // A box of `size` centred on the placement's origin (without its bottom
  // face when that can never be seen: goods on boards, bodies on the floor).
  void box(const Placement& at, engine::Vec3 size, Rgba col, bool bottom = true) { box(at, size, col, col, bottom); }
  // The same, its top corners in another colour (flames).
  void box(const Placement& at, engine::Vec3 size, Rgba bottom_col, Rgba top_col, bool bottom = true);
  // A mesh placed and scaled; normals are per triangle (flat shading).
  void mesh(const LocalMesh& m, const Placement& at, Rgba col);
  // A quad on the plane z, axis-aligned (floor cells, pads).
  void floor_rect(engine::Vec2 lo, engine::Vec2 hi, double z, Rgba col);
  // A flat strip of width w along a segment at height z (lane lines, edges).
  void floor_line(engine::Vec2 a, engine::Vec2 b, double w, double z, Rgba col);

 private:
  void push(engine::Vec3 p, Rgba c);
  std::vector<Vertex> v_;
  Shading shading_;
};

// The mesh in its placement frame; an unusable mesh (no triangles, non-finite
// or zero-volume bounds) gives false and leaves `out` empty.
bool make_local_mesh(const engine::TriMesh& m, LocalMesh& out);

}  // namespace wire::render
