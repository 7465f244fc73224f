#include "engine/scenario/synthetic_layout.hpp"

#include <cstdio>

namespace wire::engine {

std::string synthetic_warehouse_yaml(const SyntheticWarehouseDef& d) {
  const double pitch_y = 4.4, block_w = d.cols_per_block * 1.0;
  const double span_x = d.blocks * block_w + (d.blocks - 1) * d.cross_aisle;
  const double x0 = 0.5 * (d.size_x - span_x) + 0.5;
  const double y0 = 0.5 * (d.size_y - (d.row_pairs - 1) * pitch_y - 2.0) + 0.5;
  char buf[512];
  std::string out = "version: 1\nname: synthetic-warehouse\n";
  std::snprintf(buf, sizeof buf, "floor: {size: [%g, %g], raster: %g}\nracks:\n", d.size_x, d.size_y, d.raster);
  out += buf;
  for (int b = 0; b < d.blocks; ++b) {
    const double x = x0 + b * (block_w + d.cross_aisle);
    for (int half = 0; half < 2; ++half) {
      std::snprintf(buf, sizeof buf,
                    "  - {id: B%d%c, origin: [%.3f, %.3f], rows: %d, cols: %d, spacing: [1.0, %.1f], "
                    "shelf: {size: [1.0, 1.0, 2.0], levels: %d, goods_per_level: %d}}\n",
                    b, half ? 'N' : 'S', x, y0 + half * 1.0, d.row_pairs, d.cols_per_block, pitch_y, d.levels,
                    d.goods_per_level);
      out += buf;
    }
  }
  const double mid = 0.5 * d.size_y, east = d.size_x - 1.5;
  std::snprintf(buf, sizeof buf,
                "stations:\n"
                "  - {id: in-1, kind: inbound, pos: [1.5, %.2f]}\n"
                "  - {id: in-2, kind: inbound, pos: [1.5, %.2f]}\n"
                "  - {id: out-1, kind: outbound, pos: [%.2f, %.2f]}\n"
                "  - {id: out-2, kind: outbound, pos: [%.2f, %.2f]}\n"
                "  - {id: depot, kind: depot, pos: [1.5, 1.5]}\n"
                "  - {id: drop, kind: drop_zone, pos: [%.2f, %.2f]}\n"
                "fleet: {count: %d}\nresponders: {count: %d}\nincidents: {count: %d}\n",
                mid + 10, mid - 10, east, mid + 10, east, mid - 10, east, d.size_y - 1.5, d.fleet, d.responders,
                d.incidents);
  out += buf;
  if (d.operations >= 0) {
    std::snprintf(buf, sizeof buf, "operations: {count: %d}\n", d.operations);
    out += buf;
  }
  return out;
}

SyntheticWarehouseDef big_hall(int goods_per_level, int fleet, int responders, int operations) {
  SyntheticWarehouseDef d;
  d.size_x = 150;
  d.size_y = 100;
  d.cols_per_block = 20;
  d.row_pairs = 20;
  d.levels = 4;
  d.goods_per_level = goods_per_level;
  d.fleet = fleet;
  d.responders = responders;
  d.operations = operations;
  d.incidents = 0;
  return d;
}

}  // namespace wire::engine
