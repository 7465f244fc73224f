// The occupancy raster: the floor cut into square cells at floor.raster, each
// marked by the solid covering it, with the clearance from every cell to the
// nearest solid or wall. G' and the fire field are built on it.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/scenario/footprint.hpp"
#include "engine/base/geometry.hpp"

namespace wire::engine {

// Cell (x, y) covers [x*cell, (x+1)*cell) x [y*cell, (y+1)*cell).
struct Grid {
  int nx = 0, ny = 0;
  double cell = 0.25;

  size_t size() const { return static_cast<size_t>(nx) * ny; }
  size_t index(int x, int y) const { return static_cast<size_t>(y) * nx + x; }
  int cx(size_t i) const { return static_cast<int>(i % nx); }
  int cy(size_t i) const { return static_cast<int>(i / nx); }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < nx && y < ny; }
  Vec2 centre(int x, int y) const { return {(x + 0.5) * cell, (y + 0.5) * cell}; }
  Vec2 centre(size_t i) const { return centre(cx(i), cy(i)); }
  // The cell holding p; false when p is off the grid.
  bool cell_of(Vec2 p, int& x, int& y) const {
    x = static_cast<int>(std::floor(p.x / cell));
    y = static_cast<int>(std::floor(p.y / cell));
    return inside(x, y);
  }
};

struct OccupancyRaster {
  Grid grid;
  std::vector<int32_t> owner;     // index into the solids list, -1 where free
  std::vector<float> clearance;   // m from the cell centre to the nearest solid cell or wall

  bool solid(size_t i) const { return owner[i] >= 0; }
};

// Marks every cell that a solid's footprint overlaps (with positive area), and
// computes the clearance field (exact Euclidean distance transform).
OccupancyRaster rasterise(Vec2 floor_size, double cell, const std::vector<Solid>& solids);

// Cells where a body of half-width `half_width` may stand.
std::vector<uint8_t> free_mask(const OccupancyRaster& r, double half_width);

// Whether point p lies in a cell `mask` marks, and the segment a-b, sampled
// every `step` m, ends included.
bool on_mask(const Grid& g, const std::vector<uint8_t>& mask, Vec2 p);
bool segment_on_mask(const Grid& g, const std::vector<uint8_t>& mask, Vec2 a, Vec2 b, double step);

}  // namespace wire::engine
