// 4x4 matrices for the cameras, column-major as OpenGL loads them.
#pragma once

#include <array>
#include <cmath>

#include "engine/base/geometry.hpp"

namespace wire::render {

struct Mat4 {
  std::array<float, 16> m{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  float& at(int row, int col) { return m[col * 4 + row]; }
  float at(int row, int col) const { return m[col * 4 + row]; }
};

inline Mat4 operator*(const Mat4& a, const Mat4& b) {
  Mat4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      float s = 0;
      for (int k = 0; k < 4; ++k) s += a.at(i, k) * b.at(k, j);
      r.at(i, j) = s;
    }
  return r;
}

// Homogeneous transform of a point; returns x, y, z after the divide and w.
inline std::array<double, 4> transform(const Mat4& a, engine::Vec3 p) {
  std::array<double, 4> r{};
  for (int i = 0; i < 4; ++i) r[i] = a.at(i, 0) * p.x + a.at(i, 1) * p.y + a.at(i, 2) * p.z + a.at(i, 3);
  if (r[3] != 0) {
    r[0] /= r[3];
    r[1] /= r[3];
    r[2] /= r[3];
  }
  return r;
}

inline Mat4 look_at(engine::Vec3 eye, engine::Vec3 target, engine::Vec3 up) {
  auto sub = [](engine::Vec3 a, engine::Vec3 b) { return engine::Vec3{a.x - b.x, a.y - b.y, a.z - b.z}; };
  auto cross = [](engine::Vec3 a, engine::Vec3 b) {
    return engine::Vec3{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  };
  auto dot = [](engine::Vec3 a, engine::Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; };
  auto unit = [&](engine::Vec3 a) {
    const double n = std::sqrt(dot(a, a));
    return n > 0 ? engine::Vec3{a.x / n, a.y / n, a.z / n} : a;
  };
  const engine::Vec3 f = unit(sub(target, eye)), s = unit(cross(f, up)), u = cross(s, f);
  Mat4 r;
  r.at(0, 0) = float(s.x), r.at(0, 1) = float(s.y), r.at(0, 2) = float(s.z), r.at(0, 3) = float(-dot(s, eye));
  r.at(1, 0) = float(u.x), r.at(1, 1) = float(u.y), r.at(1, 2) = float(u.z), r.at(1, 3) = float(-dot(u, eye));
  r.at(2, 0) = float(-f.x), r.at(2, 1) = float(-f.y), r.at(2, 2) = float(-f.z), r.at(2, 3) = float(dot(f, eye));
  return r;
}

inline Mat4 perspective(double fovy_deg, double aspect, double near, double far) {
  const double t = 1.0 / std::tan(fovy_deg * M_PI / 360.0);
  Mat4 r;
  r.at(0, 0) = float(t / aspect);
  r.at(1, 1) = float(t);
  r.at(2, 2) = float((far + near) / (near - far));
  r.at(2, 3) = float(2 * far * near / (near - far));
  r.at(3, 2) = -1;
  r.at(3, 3) = 0;
  return r;
}

inline Mat4 ortho(double l, double r_, double b, double t, double n, double f) {
  Mat4 r;
  r.at(0, 0) = float(2 / (r_ - l));
  r.at(1, 1) = float(2 / (t - b));
  r.at(2, 2) = float(-2 / (f - n));
  r.at(0, 3) = float(-(r_ + l) / (r_ - l));
  r.at(1, 3) = float(-(t + b) / (t - b));
  r.at(2, 3) = float(-(f + n) / (f - n));
  return r;
}

}  // namespace wire::render
