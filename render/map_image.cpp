#include "render/map_image.hpp"

#include <algorithm>
#include <cmath>

namespace wire::render {

using engine::Vec2;

Rgb map_colours::station(engine::StationKind kind) {
  switch (kind) {
    case engine::StationKind::inbound: return {60, 170, 70};
    case engine::StationKind::outbound: return {60, 110, 220};
    case engine::StationKind::depot: return {150, 70, 180};
    case engine::StationKind::charger: return {230, 190, 40};
    case engine::StationKind::drop_zone: return {220, 70, 60};
  }
  return {0, 0, 0};
}

double map_scale(const engine::Scenario& s, const MapOptions& opt, bool* clamped) {
  const double side = std::max(s.floor.size.x, s.floor.size.y);
  const double want = (opt.max_side_px - 2 * kMapMargin) / side, ppm = std::clamp(want, kMinPxPerM, kMaxPxPerM);
  if (clamped) *clamped = ppm != want;
  return ppm;
}

Image draw_layout_map(const engine::Scenario& s, const engine::Layout& L, const MapOptions& opt) {
  constexpr int kSuper = 2;  // supersampling for smooth edges
  const double ppm = map_scale(s, opt);
  const int w = static_cast<int>(std::ceil(s.floor.size.x * ppm)) + 2 * kMapMargin;
  const int h = static_cast<int>(std::ceil(s.floor.size.y * ppm)) + 2 * kMapMargin;
  Image big(w * kSuper, h * kSuper, map_colours::background);
  Canvas c(big, ppm * kSuper, kMapMargin * kSuper, s.floor.size.y);
  const Vec2 fs = s.floor.size;
  c.fill_polygon({{0, 0}, {fs.x, 0}, {fs.x, fs.y}, {0, fs.y}}, map_colours::floor);

  // Where AGV centres may go, cell by cell.
  const engine::Grid& g = L.raster.grid;
  for (size_t i = 0; i < L.agv_free.size(); ++i) {
    if (!L.agv_free[i]) continue;
    const double x = g.cx(i) * g.cell, y = g.cy(i) * g.cell;
    c.fill_polygon({{x, y}, {x + g.cell, y}, {x + g.cell, y + g.cell}, {x, y + g.cell}}, map_colours::agv_floor);
  }
  for (const engine::Station& st : s.stations) {
    const auto fp = engine::station_footprint(st, s.fleet).points;
    c.fill_polygon(fp, map_colours::station(st.kind), 0.35);
    c.outline(fp, 0.06, map_colours::station(st.kind));
  }
  for (const engine::Solid& solid : L.solids) {
    const Rgb col = solid.kind == engine::SolidKind::shelf ? map_colours::shelf : map_colours::obstacle;
    if (solid.triangles.empty()) {
      c.fill_polygon(solid.hull.points, col);
    } else {
      for (const auto& t : solid.triangles) c.fill_polygon({t[0], t[1], t[2]}, col);
    }
    const Rgb dark{static_cast<uint8_t>(col[0] * 0.6), static_cast<uint8_t>(col[1] * 0.6), static_cast<uint8_t>(col[2] * 0.6)};
    c.outline(solid.hull.points, 0.04, dark);
  }
  if (opt.draw_graph) {
    for (const engine::ShelfAccess& a : L.gp.access) {
      const Vec2 fc = s.shelf_face(a.shelf, a.face).centre;
      c.line(fc, L.gp.nodes[a.node].pos, 0.03, map_colours::access, 0.6);
    }
    for (const engine::OpEdge& e : L.gp.edges) c.polyline(e.path, 0.09, map_colours::edge);
    for (const engine::OpNode& n : L.gp.nodes) {
      if (n.roles & engine::kStation) {
        c.disc(n.pos, 0.28, map_colours::station(s.stations[n.station].kind));
        c.disc(n.pos, 0.12, {255, 255, 255});
      } else if (n.roles & engine::kAccess) {
        c.disc(n.pos, 0.15, map_colours::access);
      } else {
        c.disc(n.pos, 0.17, map_colours::junction);
      }
    }
  }
  if (opt.draw_graph && opt.draw_lanes) {
    // One-way lanes: a line and an arrowhead at its middle, pointing the way.
    const engine::LaneGraph& lanes = L.lanes;
    for (size_t e = 0; e < lanes.g.edges.size(); ++e) {
      if (!lanes.one_way[e]) continue;
      const engine::OpEdge& ed = lanes.g.edges[e];
      const Vec2 a = ed.path.front(), b = ed.path.back();
      c.line(a, b, 0.05, map_colours::lane);
      const double len = distance(a, b);
      if (len <= 0) continue;
      const Vec2 d = (1.0 / len) * (b - a), n{-d.y, d.x}, m = 0.5 * (a + b);
      c.fill_polygon({m + 0.18 * d, m - 0.14 * d + 0.12 * n, m - 0.14 * d - 0.12 * n}, map_colours::lane);
    }
    for (size_t i = L.gp.nodes.size(); i < lanes.g.nodes.size(); ++i) c.disc(lanes.g.nodes[i].pos, 0.08, map_colours::lane);
  }
  if (opt.draw_graph) {
    // G' nodes responders cannot reach from the depot: a cross over them.
    for (size_t n = 0; n < L.gp.nodes.size() && n < L.responder_reachable.size(); ++n) {
      if (L.responder_reachable[engine::NodeId(n)]) continue;
      const Vec2 p = L.gp.nodes[engine::NodeId(n)].pos;
      c.line(p + Vec2{-0.3, -0.3}, p + Vec2{0.3, 0.3}, 0.08, map_colours::unreachable);
      c.line(p + Vec2{-0.3, 0.3}, p + Vec2{0.3, -0.3}, 0.08, map_colours::unreachable);
    }
  }
  return downsample(big, kSuper);
}

}  // namespace wire::render
