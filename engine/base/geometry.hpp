// Small 2D/3D geometry on the floor plane: vectors, oriented boxes, convex polygons.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace wire::engine {

struct Vec2 {
  double x = 0, y = 0;
  friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
  friend bool operator==(Vec2 a, Vec2 b) = default;
};

struct Vec3 {
  double x = 0, y = 0, z = 0;
  friend bool operator==(Vec3 a, Vec3 b) = default;
};

inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }
inline double distance(Vec2 a, Vec2 b) { return norm(a - b); }
// distance(a, b) > r and distance(a, b) < r (r >= 0), the same answers bit for
// bit, with a square root only within a hair of r (per pair and physics step,
// the root was a quarter of the contact counts).
inline bool farther_than(Vec2 a, Vec2 b, double r) {
  const double d2 = dot(a - b, a - b), r2 = r * r;
  if (d2 > r2 * (1 + 1e-9)) return true;
  if (d2 < r2 * (1 - 1e-9)) return false;
  return std::sqrt(d2) > r;
}
inline bool closer_than(Vec2 a, Vec2 b, double r) {
  const double d2 = dot(a - b, a - b), r2 = r * r;
  if (d2 > r2 * (1 + 1e-9)) return false;
  if (d2 < r2 * (1 - 1e-9)) return true;
  return std::sqrt(d2) < r;
}
inline Vec2 rotate(Vec2 v, double yaw_rad) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}
inline double deg_to_rad(double deg) { return deg * (M_PI / 180.0); }

// A vertical face of a box in the box's own frame, with its outward normal.
enum class Face : uint8_t { pos_x = 0, pos_y, neg_x, neg_y };
inline constexpr int kFaces = 4;
inline Vec2 local_normal(Face f) {
  switch (f) {
    case Face::pos_x: return {1, 0};
    case Face::pos_y: return {0, 1};
    case Face::neg_x: return {-1, 0};
    case Face::neg_y: return {0, -1};
  }
  return {0, 0};
}
const char* face_name(Face f);  // "+x", "+y", "-x", "-y"

struct Aabb2 {
  Vec2 min{1e300, 1e300}, max{-1e300, -1e300};
  void add(Vec2 p);
  bool overlaps(const Aabb2& o) const;
};

// Counter-clockwise convex polygon in floor coordinates.
struct ConvexPolygon {
  std::vector<Vec2> points;
  Aabb2 bounds() const;
  bool contains(Vec2 p, double eps = 1e-9) const;
};

// The footprint of a box of extent `size` centred at `centre`, turned by `yaw_rad`.
ConvexPolygon oriented_rect(Vec2 centre, Vec2 size, double yaw_rad);

// Convex hull (Andrew's monotone chain); collinear points dropped, CCW order.
ConvexPolygon convex_hull(std::vector<Vec2> points);

// Separating-axis penetration depth of two convex polygons: > 0 when their
// interiors overlap by that much along the best separating axis, <= 0 when they
// are apart or only touch.
double penetration(const ConvexPolygon& a, const ConvexPolygon& b);
// The same for two oriented rectangles (centre, extent, yaw), allocating nothing.
double rect_penetration(Vec2 ca, Vec2 sa, double ya, Vec2 cb, Vec2 sb, double yb);
// And of an oriented rectangle and a convex polygon, allocating nothing.
double rect_penetration(Vec2 c, Vec2 s, double yaw, const ConvexPolygon& b);
// rect_penetration(c, s, yaw, b) > depth, stopping at the first axis that
// says no (the rectangle's own first: a footprint beside a rack face is
// told apart from it there, without projecting on every edge of its hull).
bool rect_penetrates(Vec2 c, Vec2 s, double yaw, const ConvexPolygon& b, double depth);
// Half the extent along x and y of a rectangle of extent s turned by yaw.
Vec2 rect_half_bounds(Vec2 s, double yaw);

// Distance from p to the segment ab.
double point_segment_distance(Vec2 p, Vec2 a, Vec2 b);
// Distance between two oriented rectangles (centre, extent, yaw), 0 where
// they overlap; an extent may be 0 (a segment, a point).
double rect_distance(Vec2 ca, Vec2 sa, double ya, Vec2 cb, Vec2 sb, double yb);
// The same from their corners (rect_corners) and unit x axes, for rectangles
// met many times; where they are `enough` apart or more it may stop there
// and return a smaller distance that is still at least `enough`.
std::array<Vec2, 4> rect_corners(Vec2 centre, Vec2 size, double yaw_rad);
double rect_distance(const std::array<Vec2, 4>& a, Vec2 ua, const std::array<Vec2, 4>& b, Vec2 ub,
                     double enough = 1e300);

// Same test for a triangle against an axis-aligned square (for rasterising).
bool triangle_overlaps_box(const std::array<Vec2, 3>& tri, const Aabb2& box, double eps);

}  // namespace wire::engine
