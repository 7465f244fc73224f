// Large generated warehouses (scenario text) for benchmarks and scale tests.
#pragma once

#include <string>

namespace wire::engine {

// Blocks of back-to-back double rows of shelves with aisles between the pairs
// and cross-aisles between the blocks, stations on the west and east walls.
struct SyntheticWarehouseDef {
  double size_x = 120, size_y = 80;  // m
  int blocks = 4;                    // along x, split by cross-aisles
  int cols_per_block = 25;           // shelves per row in a block (1 m pitch)
  int row_pairs = 15;                // double rows along y (4.4 m pitch)
  double cross_aisle = 3.0;          // m
  double raster = 0.25;
  int levels = 3, goods_per_level = 2;  // per shelf
  int fleet = 40, responders = 4, incidents = 8;
  int operations = -1;                  // -1: the format's default
};

// A valid SCENARIO_FORMAT v1 document; blocks x pairs x 2 x cols shelves
// (3,000 with the defaults).
std::string synthetic_warehouse_yaml(const SyntheticWarehouseDef& def = {});

// Issue 15's 150 x 100 m hall of 3,200 shelves (4 levels), with no incidents:
// the benchmarks' and the scale tests' hall.
SyntheticWarehouseDef big_hall(int goods_per_level, int fleet, int responders, int operations);

}  // namespace wire::engine
