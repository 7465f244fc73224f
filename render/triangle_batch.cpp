#include "render/triangle_batch.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace wire::render {

using engine::Vec2;
using engine::Vec3;

namespace {
Vec3 sub(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 cross3(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
Vec3 unit(Vec3 a) {
  const double n = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  return n > 0 ? Vec3{a.x / n, a.y / n, a.z / n} : Vec3{0, 0, 1};
}
bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

Rgba lit_colour(Rgba c, Vec3 n, bool two_sided) {
  // Sun from the north east, high; a cool fill from the south west, low.
  static const Vec3 sun = unit({0.35, 0.55, 1.0}), fill = unit({-0.6, -0.4, 0.5});
  auto facing = [&](Vec3 l) {
    const double d = n.x * l.x + n.y * l.y + n.z * l.z;
    return two_sided ? std::abs(d) : std::max(0.0, d);
  };
  const double k = 0.42 + 0.62 * facing(sun) + 0.2 * facing(fill);
  auto f = [k](uint8_t v) { return static_cast<uint8_t>(std::min(255.0, std::round(v * k))); };
  return {f(c.r), f(c.g), f(c.b), c.a};
}

Placement Placement::yawed(Vec3 pos, double yaw_rad, Vec3 scale) {
  Placement p;
  p.pos = pos;
  p.rot = {0, 0, std::sin(0.5 * yaw_rad), std::cos(0.5 * yaw_rad)};
  p.scale = scale;
  return p;
}

Vec3 Placement::rotate(Vec3 v) const {
  // v' = v + 2 q_w (q x v) + 2 q x (q x v)
  const Vec3 q{rot[0], rot[1], rot[2]};
  const double w = rot[3];
  const Vec3 t = cross3(q, v);
  const Vec3 t2 = cross3(q, t);
  return {v.x + 2 * (w * t.x + t2.x), v.y + 2 * (w * t.y + t2.y), v.z + 2 * (w * t.z + t2.z)};
}

Vec3 Placement::apply(Vec3 p) const {
  const Vec3 r = rotate({p.x * scale.x, p.y * scale.y, p.z * scale.z});
  return {pos.x + r.x, pos.y + r.y, pos.z + r.z};
}

const std::vector<Vec3>& unit_box_corners() {
  static const std::vector<Vec3> corners = [] {
    std::vector<Vec3> c;
    // Six faces, two counter-clockwise triangles each (seen from outside).
    const int faces[6][4][3] = {
        {{1, -1, -1}, {1, 1, -1}, {1, 1, 1}, {1, -1, 1}},      // +x
        {{-1, 1, -1}, {-1, -1, -1}, {-1, -1, 1}, {-1, 1, 1}},  // -x
        {{1, 1, -1}, {-1, 1, -1}, {-1, 1, 1}, {1, 1, 1}},      // +y
        {{-1, -1, -1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, 1}},  // -y
        {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}},      // +z
        {{-1, 1, -1}, {1, 1, -1}, {1, -1, -1}, {-1, -1, -1}},  // -z
    };
    for (const auto& f : faces)
      for (int k : {0, 1, 2, 0, 2, 3}) c.push_back({0.5 * f[k][0], 0.5 * f[k][1], 0.5 * f[k][2]});
    return c;
  }();
  return corners;
}

void TriangleBatch::push(Vec3 p, Rgba c) { v_.push_back({{float(p.x), float(p.y), float(p.z)}, {c.r, c.g, c.b, c.a}}); }

void TriangleBatch::triangle(Vec3 a, Vec3 b, Vec3 c, Rgba ca, Rgba cb, Rgba cc) {
  if (shading_ != Shading::emissive) {
    const Vec3 n = unit(cross3(sub(b, a), sub(c, a)));
    const bool two = shading_ == Shading::lit_two_sided;
    ca = lit_colour(ca, n, two), cb = lit_colour(cb, n, two), cc = lit_colour(cc, n, two);
  }
  push(a, ca);
  push(b, cb);
  push(c, cc);
}

void TriangleBatch::box(const Placement& at, Vec3 size, Rgba bottom_col, Rgba top_col, bool bottom) {
  Placement p = at;
  p.scale = {at.scale.x * size.x, at.scale.y * size.y, at.scale.z * size.z};
  const auto& c = unit_box_corners();
  auto colour = [&](Vec3 corner) { return corner.z > 0 ? top_col : bottom_col; };
  const size_t end = bottom ? c.size() : c.size() - 6;  // the -z face comes last
  for (size_t i = 0; i + 2 < end; i += 3)
    triangle(p.apply(c[i]), p.apply(c[i + 1]), p.apply(c[i + 2]), colour(c[i]), colour(c[i + 1]), colour(c[i + 2]));
}

void TriangleBatch::mesh(const LocalMesh& m, const Placement& at, Rgba col) {
  for (size_t i = 0; i + 2 < m.corners.size(); i += 3)
    triangle(at.apply(m.corners[i]), at.apply(m.corners[i + 1]), at.apply(m.corners[i + 2]), col);
}

void TriangleBatch::floor_rect(Vec2 lo, Vec2 hi, double z, Rgba col) {
  const Vec3 a{lo.x, lo.y, z}, b{hi.x, lo.y, z}, c{hi.x, hi.y, z}, d{lo.x, hi.y, z};
  triangle(a, b, c, col);
  triangle(a, c, d, col);
}

void TriangleBatch::floor_line(Vec2 a, Vec2 b, double w, double z, Rgba col) {
  const Vec2 d = b - a;
  const double len = engine::norm(d);
  if (len <= 0) return;
  const Vec2 side{-d.y / len * 0.5 * w, d.x / len * 0.5 * w};
  const Vec3 p0{a.x - side.x, a.y - side.y, z}, p1{b.x - side.x, b.y - side.y, z}, p2{b.x + side.x, b.y + side.y, z},
      p3{a.x + side.x, a.y + side.y, z};
  triangle(p0, p1, p2, col);  // counter-clockwise seen from above
  triangle(p0, p2, p3, col);
}

namespace {
// A mesh is closed and consistently wound when every edge, taken between
// corner positions, is walked once each way. Then its signed volume says
// whether it is wound outward; an inward one is turned.
void orient(LocalMesh& m) {
  using Key = std::tuple<long, long, long>;
  auto key = [](Vec3 p) { return Key{std::lround(p.x * 1e5), std::lround(p.y * 1e5), std::lround(p.z * 1e5)}; };
  std::map<std::pair<Key, Key>, int> edges;
  double volume = 0;
  for (size_t i = 0; i + 2 < m.corners.size(); i += 3) {
    const Vec3 a = m.corners[i], b = m.corners[i + 1], c = m.corners[i + 2];
    const Vec3 bc = cross3(b, c);
    volume += a.x * bc.x + a.y * bc.y + a.z * bc.z;
    for (int k = 0; k < 3; ++k) ++edges[{key(m.corners[i + k]), key(m.corners[i + (k + 1) % 3])}];
  }
  m.closed = true;
  for (const auto& [e, n] : edges) {
    const auto back = edges.find({e.second, e.first});
    if (n != 1 || back == edges.end() || back->second != 1) {
      m.closed = false;
      return;
    }
  }
  if (volume < 0)
    for (size_t i = 0; i + 2 < m.corners.size(); i += 3) std::swap(m.corners[i + 1], m.corners[i + 2]);
}
}  // namespace

bool make_local_mesh(const engine::TriMesh& m, LocalMesh& out) {
  out = {};
  const Vec3 e = m.extent();
  if (m.triangles.empty() || !finite(m.min) || !finite(m.max) || e.x <= 0 || e.y <= 0 || e.z <= 0) return false;
  const double cx = 0.5 * (m.min.x + m.max.x), cy = 0.5 * (m.min.y + m.max.y);
  out.corners.reserve(m.triangles.size() * 3);
  for (const auto& t : m.triangles)
    for (uint32_t k : t) {
      if (k >= m.vertices.size() || !finite(m.vertices[k])) {
        out = {};
        return false;
      }
      const Vec3 v = m.vertices[k];
      out.corners.push_back({v.x - cx, v.y - cy, v.z - m.min.z});
    }
  out.extent = e;
  orient(out);
  return true;
}

}  // namespace wire::render
