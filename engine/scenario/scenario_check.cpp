#include "engine/scenario/scenario_check.hpp"

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <unordered_map>

#include "engine/scenario/footprint.hpp"

namespace wire::engine {
namespace {

constexpr double kOverlapTolerance = 1e-3;  // m: touching and rounding are fine
constexpr double kEdgeTolerance = 1e-6;     // m: on the floor's edge is fine

struct Item {
  ConvexPolygon poly;
  std::string what;  // "shelf 'A-0-1'"
  std::string key;
  SourceLoc loc;
  enum class Edge { whole, centre, some } on_floor = Edge::whole;  // how much must lie on the floor
};

std::string span(double lo, double hi) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g..%.3g", lo, hi);
  return buf;
}

void check_on_floor(const Scenario& s, const Item& it) {
  const Aabb2 b = it.poly.bounds();
  const Vec2 fs = s.floor.size;
  bool off = false;
  switch (it.on_floor) {
    case Item::Edge::whole:
      off = b.min.x < -kEdgeTolerance || b.min.y < -kEdgeTolerance || b.max.x > fs.x + kEdgeTolerance ||
            b.max.y > fs.y + kEdgeTolerance;
      break;
    case Item::Edge::centre: {
      const Vec2 c = 0.5 * (b.min + b.max);
      off = c.x <= 0 || c.y <= 0 || c.x >= fs.x || c.y >= fs.y;
      break;
    }
    case Item::Edge::some:
      off = b.max.x <= 0 || b.max.y <= 0 || b.min.x >= fs.x || b.min.y >= fs.y;
      break;
  }
  if (off)
    throw InputError(it.loc, it.key,
                     it.what + " lies off the floor (it spans x " + span(b.min.x, b.max.x) + ", y " +
                         span(b.min.y, b.max.y) + "; the floor is x " + span(0, s.floor.size.x) + ", y " +
                         span(0, s.floor.size.y) + ")");
}

}  // namespace

void check_scenario_geometry(const Scenario& s) {
  std::vector<Item> items;
  // Shelves lie wholly on the floor. Obstacles may reach past its edge (a
  // wall along it); a station without an explicit size needs only its centre
  // on the floor (whether an AGV fits there is a question of reachability).
  for (const Solid& solid : build_solids(s))
    items.push_back({solid.hull, describe_solid(s, solid), solid_key(s, solid), solid_loc(s, solid),
                     solid.kind == SolidKind::shelf ? Item::Edge::whole : Item::Edge::some});
  for (const Station& st : s.stations)
    items.push_back({station_footprint(st, s.fleet), std::string("station '") + st.id + "'", st.key, st.loc,
                     st.size ? Item::Edge::whole : Item::Edge::centre});
  for (const Item& it : items) check_on_floor(s, it);

  // Candidate pairs from a bucket grid, exact test by separating axes.
  const double bucket = 4.0;
  const int nx = std::max(1, static_cast<int>(std::ceil(s.floor.size.x / bucket)));
  const int ny = std::max(1, static_cast<int>(std::ceil(s.floor.size.y / bucket)));
  std::vector<std::vector<int>> grid(static_cast<size_t>(nx) * ny);
  const auto clampi = [](int v, int hi) { return std::min(std::max(v, 0), hi - 1); };
  for (size_t i = 0; i < items.size(); ++i) {
    const Aabb2 b = items[i].poly.bounds();
    const int x0 = clampi(static_cast<int>(b.min.x / bucket), nx), x1 = clampi(static_cast<int>(b.max.x / bucket), nx);
    const int y0 = clampi(static_cast<int>(b.min.y / bucket), ny), y1 = clampi(static_cast<int>(b.max.y / bucket), ny);
    std::vector<int> seen;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        for (int j : grid[static_cast<size_t>(y) * nx + x]) {
          if (std::find(seen.begin(), seen.end(), j) != seen.end()) continue;
          seen.push_back(j);
          if (!b.overlaps(items[j].poly.bounds())) continue;
          const double depth = penetration(items[i].poly, items[j].poly);
          if (depth > kOverlapTolerance) {
            char d[32];
            std::snprintf(d, sizeof d, "%.3g", depth);
            throw InputError(items[i].loc, items[i].key,
                             items[i].what + " overlaps " + items[j].what + " (" + items[j].key + " at " +
                                 to_string(items[j].loc) + ") by " + d + " m");
          }
        }
        grid[static_cast<size_t>(y) * nx + x].push_back(static_cast<int>(i));
      }
    }
  }
}

void check_env_config(const EnvConfig& c, const SourceLoc& where) {
  using L = EnvLimits;
  const auto bad = [&](const char* key, const std::string& what) { throw InputError(where, key, what); };
  const auto range = [](double lo, double hi) { return "must be between " + format_number(lo) + " and " + format_number(hi); };
  if (c.grid < L::grid_min || c.grid > L::grid_max) bad("env.grid", range(L::grid_min, L::grid_max) + ", got " + std::to_string(c.grid));
  if (c.grid % 2 == 0) bad("env.grid", "must be odd, so that the grid has a centre cell, got " + std::to_string(c.grid));
  if (!(c.cell >= L::cell_min && c.cell <= L::cell_max)) bad("env.cell", range(L::cell_min, L::cell_max) + " m, got " + format_number(c.cell));
  if (c.max_moves < L::max_moves_min || c.max_moves > L::max_moves_max)
    bad("env.max_moves", range(L::max_moves_min, L::max_moves_max) + ", got " + std::to_string(c.max_moves));
  if (c.max_incidents < 0 || c.max_incidents > L::max_incidents_max)
    bad("env.max_incidents", range(0, L::max_incidents_max) + ", got " + std::to_string(c.max_incidents));
  if (!(c.unsafe_budget >= 0 && c.unsafe_budget <= 1)) bad("env.unsafe_budget", range(0, 1) + ", got " + format_number(c.unsafe_budget));
}

}  // namespace wire::engine
