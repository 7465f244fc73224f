// Whether an AGV's footprint stays clear of every solid and on the floor
// while it drives a segment or turns in place: the exact test behind the
// lanes AGVs drive and the check that a fleet fits its layout. The raster's
// clearance field is a cell coarse (0.25 m in the shipped layouts), too
// coarse for a footprint that passes shelves by a few centimetres.
#pragma once

#include <vector>

#include "engine/base/geometry.hpp"
#include "engine/layout/raster.hpp"
#include "engine/scenario/footprint.hpp"

namespace wire::engine {

// The worst overlap found: depth > 0 when the footprint (grown by the
// margin) overlaps solid `solid` (-1: the floor's edge) by that much, with
// the footprint's centre at `at`.
struct SweepHit {
  double depth = -1;
  Vec2 at;
  int solid = -1;
  bool clear() const { return depth <= 0; }
};

class FootprintSweep {
 public:
  // `size`: the footprint's extent along and across its heading; `margin`:
  // what it must keep from solids and the floor's edge.
  FootprintSweep(const std::vector<Solid>& solids, const OccupancyRaster& r, Vec2 floor, Vec2 size, double margin);

  // The footprint at p, heading `yaw` (rad).
  SweepHit at(Vec2 p, double yaw) const;
  // Driving from a to b heading along the segment (every 5 cm, ends included).
  SweepHit drive(Vec2 a, Vec2 b) const;
  // Turning in place at p from one heading to another, the least way round
  // (a footprint turned half round is the same; the AGV may back out), every
  // 3 degrees, ends included.
  SweepHit turn(Vec2 p, double from_yaw, double to_yaw) const;

  Vec2 size() const { return size_; }

 private:
  const std::vector<Solid>& solids_;
  const OccupancyRaster& r_;
  Vec2 floor_, size_;
  mutable std::vector<int32_t> seen_;  // owners met in one `at` (small; reused)
};

// The heading of travel from a to b (rad).
double heading(Vec2 a, Vec2 b);

}  // namespace wire::engine
