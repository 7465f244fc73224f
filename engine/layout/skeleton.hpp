// The centre lines of free space: a connected, one-cell-wide skeleton of a
// mask, from which G' takes its corridors and intersections.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/layout/raster.hpp"

namespace wire::engine {

// Skeleton neighbours of cell i (8-connected, but a diagonal step is dropped
// where an orthogonal two-step path exists, so a staircase is a line, not a
// chain of junctions). Writes up to 8 indices into out; returns how many.
int skeleton_neighbours(const Grid& g, const std::vector<uint8_t>& skel, size_t i, size_t out[8]);

// Zhang-Suen thinning of `m` in place (the first step of skeletonise).
void zhang_suen_thin(const Grid& g, std::vector<uint8_t>& m);

// Zhang-Suen thinning of `mask` (one connected region), repaired to stay
// connected and to keep at least one cell, then pruned of spurs shorter than
// about 1.5x the local half-width of the region (`depth`: metres from each cell
// to the region's border).
std::vector<uint8_t> skeletonise(const Grid& g, const std::vector<uint8_t>& mask, const std::vector<float>& depth);

}  // namespace wire::engine
