#include "engine/base/geometry.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <span>

namespace wire::engine {

void Aabb2::add(Vec2 p) {
  min = {std::min(min.x, p.x), std::min(min.y, p.y)};
  max = {std::max(max.x, p.x), std::max(max.y, p.y)};
}

bool Aabb2::overlaps(const Aabb2& o) const {
  return min.x < o.max.x && o.min.x < max.x && min.y < o.max.y && o.min.y < max.y;
}

Aabb2 ConvexPolygon::bounds() const {
  Aabb2 box;
  for (Vec2 p : points) box.add(p);
  return box;
}

bool ConvexPolygon::contains(Vec2 p, double eps) const {
  const size_t n = points.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = points[i], b = points[(i + 1) % n];
    if (cross(b - a, p - a) < -eps * norm(b - a)) return false;
  }
  return true;
}

ConvexPolygon oriented_rect(Vec2 centre, Vec2 size, double yaw_rad) {
  const double hx = 0.5 * size.x, hy = 0.5 * size.y;
  ConvexPolygon poly;
  for (Vec2 corner : {Vec2{-hx, -hy}, Vec2{hx, -hy}, Vec2{hx, hy}, Vec2{-hx, hy}})
    poly.points.push_back(centre + rotate(corner, yaw_rad));
  return poly;
}

ConvexPolygon convex_hull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  ConvexPolygon hull;
  if (pts.size() < 3) {
    hull.points = pts;
    return hull;
  }
  std::vector<Vec2> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 1] - h[k - 2], pts[i - 1] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  hull.points = std::move(h);
  return hull;
}

namespace {

// Overlap of the projections of a and b on axis (not necessarily unit length).
double projected_overlap(std::span<const Vec2> a, std::span<const Vec2> b, Vec2 axis) {
  const double len = norm(axis);
  if (len == 0) return std::numeric_limits<double>::infinity();
  double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
  for (Vec2 p : a) {
    const double d = dot(p, axis);
    amin = std::min(amin, d);
    amax = std::max(amax, d);
  }
  for (Vec2 p : b) {
    const double d = dot(p, axis);
    bmin = std::min(bmin, d);
    bmax = std::max(bmax, d);
  }
  return (std::min(amax, bmax) - std::max(amin, bmin)) / len;
}

double min_overlap_on_edges(std::span<const Vec2> poly, std::span<const Vec2> a, std::span<const Vec2> b) {
  double best = std::numeric_limits<double>::infinity();
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 e = poly[(i + 1) % n] - poly[i];
    best = std::min(best, projected_overlap(a, b, {-e.y, e.x}));
  }
  return best;
}

// Whether a and b overlap by more than `depth` along every normal of
// poly's edges (an axis of no length, or an overlap that is NaN, counts as
// overlapping: min_overlap_on_edges passes over them too).
bool overlaps_on_edges(std::span<const Vec2> poly, std::span<const Vec2> a, std::span<const Vec2> b, double depth) {
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 e = poly[(i + 1) % n] - poly[i];
    if (projected_overlap(a, b, {-e.y, e.x}) <= depth) return false;
  }
  return true;
}

}  // namespace

double penetration(const ConvexPolygon& a, const ConvexPolygon& b) {
  if (a.points.size() < 3 || b.points.size() < 3) return -1;
  return std::min(min_overlap_on_edges(a.points, a.points, b.points),
                  min_overlap_on_edges(b.points, a.points, b.points));
}

// oriented_rect's corners without the heap: these run per pair per step.
std::array<Vec2, 4> rect_corners(Vec2 c, Vec2 s, double yaw) {
  const double hx = 0.5 * s.x, hy = 0.5 * s.y;
  return {c + rotate({-hx, -hy}, yaw), c + rotate({hx, -hy}, yaw), c + rotate({hx, hy}, yaw), c + rotate({-hx, hy}, yaw)};
}

double rect_penetration(Vec2 ca, Vec2 sa, double ya, Vec2 cb, Vec2 sb, double yb) {
  const std::array<Vec2, 4> a = rect_corners(ca, sa, ya), b = rect_corners(cb, sb, yb);
  return std::min(min_overlap_on_edges(a, a, b), min_overlap_on_edges(b, a, b));
}

double rect_penetration(Vec2 c, Vec2 s, double yaw, const ConvexPolygon& b) {
  if (b.points.size() < 3) return -1;
  const std::array<Vec2, 4> a = rect_corners(c, s, yaw);
  return std::min(min_overlap_on_edges(a, a, b.points), min_overlap_on_edges(b.points, a, b.points));
}

Vec2 rect_half_bounds(Vec2 s, double yaw) {
  const double c = std::abs(std::cos(yaw)), n = std::abs(std::sin(yaw));
  return {0.5 * (c * s.x + n * s.y), 0.5 * (n * s.x + c * s.y)};
}

bool rect_penetrates(Vec2 c, Vec2 s, double yaw, const ConvexPolygon& b, double depth) {
  if (b.points.size() < 3) return -1 > depth;
  const std::array<Vec2, 4> a = rect_corners(c, s, yaw);
  return overlaps_on_edges(a, a, b.points, depth) && overlaps_on_edges(b.points, a, b.points, depth);
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double l2 = dot(d, d);
  const double t = l2 > 0 ? std::clamp(dot(p - a, d) / l2, 0.0, 1.0) : 0.0;
  return distance(p, a + t * d);
}

double rect_distance(const std::array<Vec2, 4>& a, Vec2 ua, const std::array<Vec2, 4>& b, Vec2 ub, double enough) {
  // The widest gap along the four sides' directions: the distance if they
  // overlap along none of them (0), else a lower bound of it.
  double gap = -1e300;
  for (const Vec2 axis : {ua, Vec2{-ua.y, ua.x}, ub, Vec2{-ub.y, ub.x}}) {
    double lo_a = 1e300, hi_a = -1e300, lo_b = 1e300, hi_b = -1e300;
    for (int i = 0; i < 4; ++i) {
      lo_a = std::min(lo_a, dot(a[i], axis)), hi_a = std::max(hi_a, dot(a[i], axis));
      lo_b = std::min(lo_b, dot(b[i], axis)), hi_b = std::max(hi_b, dot(b[i], axis));
    }
    gap = std::max(gap, std::max(lo_b - hi_a, lo_a - hi_b));
    if (gap >= enough) return gap;
  }
  if (gap < 0) return 0;
  double d = 1e300;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      d = std::min(d, point_segment_distance(a[i], b[j], b[(j + 1) % 4]));
      d = std::min(d, point_segment_distance(b[i], a[j], a[(j + 1) % 4]));
    }
  return d;
}

double rect_distance(Vec2 ca, Vec2 sa, double ya, Vec2 cb, Vec2 sb, double yb) {
  return rect_distance(rect_corners(ca, sa, ya), rotate({1, 0}, ya), rect_corners(cb, sb, yb), rotate({1, 0}, yb));
}

bool triangle_overlaps_box(const std::array<Vec2, 3>& tri, const Aabb2& box, double eps) {
  const std::vector<Vec2> t(tri.begin(), tri.end());
  const std::vector<Vec2> sq = {box.min, {box.max.x, box.min.y}, box.max, {box.min.x, box.max.y}};
  // A triangle with no area is a vertical face seen from above: a wall of no
  // thickness. It blocks every cell it touches, even along a cell's edge.
  const bool flat = std::abs(cross(tri[1] - tri[0], tri[2] - tri[0])) < 1e-12;
  const auto apart = [&](Vec2 axis) {
    const double o = projected_overlap(t, sq, axis);
    return flat ? o < -eps : o <= eps;
  };
  if (apart({1, 0}) || apart({0, 1})) return false;
  for (int i = 0; i < 3; ++i) {
    const Vec2 e = tri[(i + 1) % 3] - tri[i];
    if (e.x == 0 && e.y == 0) continue;
    if (apart({-e.y, e.x})) return false;
  }
  return true;
}

const char* face_name(Face f) {
  static const char* names[kFaces] = {"+x", "+y", "-x", "-y"};
  return names[static_cast<int>(f)];
}

}  // namespace wire::engine
