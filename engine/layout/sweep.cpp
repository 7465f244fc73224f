#include "engine/layout/sweep.hpp"

#include <algorithm>
#include <cmath>

namespace wire::engine {

double heading(Vec2 a, Vec2 b) { return std::atan2(b.y - a.y, b.x - a.x); }

FootprintSweep::FootprintSweep(const std::vector<Solid>& solids, const OccupancyRaster& r, Vec2 floor, Vec2 size,
                               double margin)
    : solids_(solids),
      r_(r),
      floor_(floor),
      size_({size.x + 2 * margin, size.y + 2 * margin}) {}

SweepHit FootprintSweep::at(Vec2 p, double yaw) const {
  SweepHit hit;
  hit.at = p;
  // The floor's edge: how far the furthest corner is past it.
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double hx = 0.5 * (std::abs(c) * size_.x + std::abs(s) * size_.y);
  const double hy = 0.5 * (std::abs(s) * size_.x + std::abs(c) * size_.y);
  hit.depth = std::max({hx - p.x, p.x + hx - floor_.x, hy - p.y, p.y + hy - floor_.y});
  // The solids under the footprint's bounding box: each one's hull, exactly.
  const Grid& g = r_.grid;
  int x0, y0, x1, y1;
  g.cell_of({p.x - hx, p.y - hy}, x0, y0);
  g.cell_of({p.x + hx, p.y + hy}, x1, y1);
  seen_.clear();
  for (int y = std::max(y0, 0); y <= std::min(y1, g.ny - 1); ++y)
    for (int x = std::max(x0, 0); x <= std::min(x1, g.nx - 1); ++x) {
      const int32_t o = r_.owner[g.index(x, y)];
      if (o < 0 || std::find(seen_.begin(), seen_.end(), o) != seen_.end()) continue;
      seen_.push_back(o);
      const double d = rect_penetration(p, size_, yaw, solids_[static_cast<size_t>(o)].hull);
      if (d > hit.depth) hit.depth = d, hit.solid = o;
    }
  return hit;
}

SweepHit FootprintSweep::drive(Vec2 a, Vec2 b) const {
  const double len = distance(a, b), yaw = heading(a, b);
  const int n = std::max(1, static_cast<int>(std::ceil(len / 0.05)));
  SweepHit worst;
  for (int k = 0; k <= n; ++k) {
    const double t = double(k) / n;
    const SweepHit h = at(a + t * (b - a), yaw);
    if (h.depth > worst.depth) worst = h;
  }
  return worst;
}

SweepHit FootprintSweep::turn(Vec2 p, double from_yaw, double to_yaw) const {
  // A rectangle turned half round is itself, and an AGV may back out, so
  // the least turn that gives the new heading's footprint: at most 90 degrees.
  const double kPi = 3.14159265358979323846;
  const double d = std::remainder(to_yaw - from_yaw, kPi);
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(d) / (3.0 * kPi / 180.0))));
  SweepHit worst;
  for (int k = 0; k <= n; ++k) {
    const SweepHit h = at(p, from_yaw + d * double(k) / n);
    if (h.depth > worst.depth) worst = h;
  }
  return worst;
}

}  // namespace wire::engine
