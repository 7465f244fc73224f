#include "engine/layout/raster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wire::engine {
namespace {

constexpr double kAreaEps = 1e-9;

void mark(OccupancyRaster& r, int32_t id, const Aabb2& b, auto&& overlaps) {
  const Grid& g = r.grid;
  const int x0 = std::max(0, static_cast<int>(std::floor(b.min.x / g.cell)));
  const int y0 = std::max(0, static_cast<int>(std::floor(b.min.y / g.cell)));
  const int x1 = std::min(g.nx - 1, static_cast<int>(std::floor(b.max.x / g.cell)));
  const int y1 = std::min(g.ny - 1, static_cast<int>(std::floor(b.max.y / g.cell)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const size_t i = g.index(x, y);
      if (r.owner[i] >= 0) continue;
      const Aabb2 box{{x * g.cell, y * g.cell}, {(x + 1) * g.cell, (y + 1) * g.cell}};
      if (overlaps(box)) r.owner[i] = id;
    }
  }
}

// Felzenszwalb & Huttenlocher's 1D squared distance transform. Values are
// integers well below 2^53, so every step is exact.
void edt_1d(const double* f, double* d, int n, std::vector<int>& v, std::vector<double>& z) {
  v.resize(n);
  z.resize(n + 1);
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  const auto meet = [&](int q, int p) { return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p)); };
  for (int q = 1; q < n; ++q) {
    double s = meet(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = meet(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

OccupancyRaster rasterise(Vec2 floor_size, double cell, const std::vector<Solid>& solids) {
  OccupancyRaster r;
  r.grid.cell = cell;
  r.grid.nx = std::max(1, static_cast<int>(std::ceil(floor_size.x / cell - 1e-9)));
  r.grid.ny = std::max(1, static_cast<int>(std::ceil(floor_size.y / cell - 1e-9)));
  r.owner.assign(r.grid.size(), -1);
  for (size_t s = 0; s < solids.size(); ++s) {
    const Solid& solid = solids[s];
    const int32_t id = static_cast<int32_t>(s);
    if (solid.triangles.empty()) {
      mark(r, id, solid.hull.bounds(), [&](const Aabb2& box) {
        const ConvexPolygon sq{{box.min, {box.max.x, box.min.y}, box.max, {box.min.x, box.max.y}}};
        return penetration(solid.hull, sq) > kAreaEps;
      });
    } else {
      for (const auto& tri : solid.triangles) {
        Aabb2 tb;
        for (Vec2 p : tri) tb.add(p);
        mark(r, id, tb, [&](const Aabb2& box) { return triangle_overlaps_box(tri, box, kAreaEps); });
      }
    }
  }

  // Distances in cells between centres, on a grid padded by one solid cell on
  // every side so the floor's edge counts as a wall.
  const int px = r.grid.nx + 2, py = r.grid.ny + 2;
  const double inf = 1e12;  // beyond any real squared distance, still exact
  std::vector<double> f(static_cast<size_t>(px) * py, 0.0);
  for (int y = 0; y < r.grid.ny; ++y)
    for (int x = 0; x < r.grid.nx; ++x)
      f[static_cast<size_t>(y + 1) * px + x + 1] = r.owner[r.grid.index(x, y)] >= 0 ? 0.0 : inf;
  std::vector<int> v;
  std::vector<double> z, col(std::max(px, py)), out(std::max(px, py));
  for (int x = 0; x < px; ++x) {
    for (int y = 0; y < py; ++y) col[y] = f[static_cast<size_t>(y) * px + x];
    edt_1d(col.data(), out.data(), py, v, z);
    for (int y = 0; y < py; ++y) f[static_cast<size_t>(y) * px + x] = out[y];
  }
  for (int y = 0; y < py; ++y) {
    edt_1d(&f[static_cast<size_t>(y) * px], out.data(), px, v, z);
    std::copy(out.begin(), out.begin() + px, f.begin() + static_cast<size_t>(y) * px);
  }
  r.clearance.resize(r.grid.size());
  for (int y = 0; y < r.grid.ny; ++y) {
    for (int x = 0; x < r.grid.nx; ++x) {
      const size_t i = r.grid.index(x, y);
      // Centre-to-centre distance less half a cell: exact for walls along the
      // grid, within 0.21 cell for diagonal ones.
      const double d = std::sqrt(f[static_cast<size_t>(y + 1) * px + x + 1]);
      r.clearance[i] = r.owner[i] >= 0 ? 0.0f : static_cast<float>(std::max(0.0, (d - 0.5) * cell));
    }
  }
  return r;
}

std::vector<uint8_t> free_mask(const OccupancyRaster& r, double half_width) {
  std::vector<uint8_t> m(r.grid.size());
  const float h = static_cast<float>(half_width) - 1e-6f;
  for (size_t i = 0; i < m.size(); ++i) m[i] = r.owner[i] < 0 && r.clearance[i] >= h;
  return m;
}

bool on_mask(const Grid& g, const std::vector<uint8_t>& mask, Vec2 p) {
  int x, y;
  return g.cell_of(p, x, y) && mask[g.index(x, y)];
}

bool segment_on_mask(const Grid& g, const std::vector<uint8_t>& mask, Vec2 a, Vec2 b, double step) {
  const int n = std::max(1, static_cast<int>(std::ceil(distance(a, b) / step)));
  for (int i = 0; i <= n; ++i)
    if (!on_mask(g, mask, a + (static_cast<double>(i) / n) * (b - a))) return false;
  return true;
}

}  // namespace wire::engine
