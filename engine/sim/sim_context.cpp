#include "engine/sim/sim_context.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace wire::engine {
SimContext::SimContext(const Scenario& sc, const Layout& lay) : s(sc), L(lay) {
  const OperationGraph& gp = L.gp;
  const auto arcs = [](const OperationGraph& g, IdVec<EdgeId, std::vector<double>>& out) {
    out.resize(g.edges.size());
    for (size_t e = 0; e < g.edges.size(); ++e) {
      const auto& path = g.edges[e].path;
      auto& arc = out[e];
      arc.assign(path.size(), 0.0);
      for (size_t i = 1; i < path.size(); ++i) arc[i] = arc[i - 1] + distance(path[i - 1], path[i]);
    }
  };
  arcs(gp, edge_arc);
  arcs(L.lanes.g, lane_arc);

  // The lanes along G' edges: lane edges whose ends stand for the G' edge's.
  keep_right.assign(gp.edges.size(), {});
  const LaneGraph& lanes = L.lanes;
  for (size_t e = 0; e < lanes.g.edges.size(); ++e) {
    if (!lanes.one_way[e]) continue;
    const NodeId a = lanes.g.edges[e].a, b = lanes.g.edges[e].b;
    const NodeId ga = lanes.gp_node[a], gb = lanes.gp_node[b];
    const EdgeId ge = edge_between(ga, gb);
    if (!ge.valid()) continue;
    const size_t first = gp.edges[ge].a == ga ? 0 : 2;
    keep_right[ge][first] = lanes.g.nodes[a].pos - gp.nodes[ga].pos;
    keep_right[ge][first + 1] = lanes.g.nodes[b].pos - gp.nodes[gb].pos;
  }
  in_two_lanes.assign(gp.nodes.size(), 0);
  for (size_t n = gp.nodes.size(); n < lanes.g.nodes.size(); ++n) in_two_lanes[lanes.gp_node[NodeId(n)]] = 1;

  agv_clearance = engine::agv_clearance(s);
  agv_half_diagonal = 0.5 * std::hypot(s.fleet.size.x, s.fleet.size.y);
  responder_half_diagonal = 0.5 * std::hypot(s.responders.size.x, s.responders.size.y);
  conflicts = reservation_conflicts(L.lanes.g, {s.fleet.size.x, s.fleet.size.y}, kAgvMargin);
  lane_index = LaneIndex(L.lanes.g);
  traffic = make_traffic_map(L.lanes.g, conflicts, &L.lanes.one_way, &L.lanes.junction, s.fleet.max_speed, k.plan_step,
                             k.plan_window);

  // Parking: chargers first, then places few routes pass through (a sampled
  // count of shortest paths between shelves and stations), spread apart so
  // parked AGVs never touch.
  std::vector<NodeId> order;
  for (size_t i = 0; i < s.stations.size(); ++i)
    if (s.stations[i].kind == StationKind::charger) order.push_back(gp.station_node[i]);
  std::vector<NodeId> key;
  for (size_t n = 0; n < gp.nodes.size(); ++n)
    if (gp.nodes[n].roles & (kAccess | kStation)) key.push_back(static_cast<NodeId>(n));
  IdVec<NodeId, double> through(gp.nodes.size(), 0.0);
  const size_t stride = std::max<size_t>(1, key.size() / 48);
  for (size_t k = 0; k < key.size(); k += stride) {
    const NodeDistances dist = gp.distances_from(key[k]);
    // Walk each key node back to the source along a shortest path.
    for (NodeId t : key) {
      if (!std::isfinite(dist[t])) continue;
      NodeId cur = t;
      for (size_t guard = 0; guard < gp.nodes.size() && cur != key[k]; ++guard) {
        NodeId best = kNoNode;
        for (auto l = gp.links_begin(cur); l != gp.links_end(cur); ++l)
          if (std::abs(dist[l->node] + gp.edges[l->edge].length - dist[cur]) < 1e-9 && (best == kNoNode || l->node < best))
            best = l->node;
        if (best == kNoNode) break;
        if (best != key[k]) through[best] += 1;
        cur = best;
      }
    }
  }
  std::vector<NodeId> rest;
  for (size_t n = 0; n < gp.nodes.size(); ++n) rest.push_back(NodeId(n));
  // Dead ends first, then corridor nodes serving no shelf, then shelves'
  // access points, then junctions (a parked AGV there stands in every way
  // through it), stations last; fewest routes first within each.
  const auto penalty = [&](NodeId n) {
    const OpNode& node = gp.nodes[n];
    int rank = gp.degree(n) <= 1 ? 0 : gp.degree(n) == 2 ? 1 : 3;
    if (rank == 1 && (node.roles & kAccess)) rank = 2;
    if (node.roles & kStation) rank = 4;
    return rank * 1e9 + through[n];
  };
  std::stable_sort(rest.begin(), rest.end(), [&](NodeId a, NodeId b) { return penalty(a) < penalty(b); });
  order.insert(order.end(), rest.begin(), rest.end());
  // On the lane graph: a node inside a two-lane corridor parks on a lane.
  for (NodeId& n : order) n = L.lanes.gp_lane[n];
  IdVec<NodeId, uint8_t> taken(L.lanes.g.nodes.size(), 0);
  for (NodeId n : order) {
    if (static_cast<int>(parking.size()) >= s.fleet.count) break;
    if (taken[n]) continue;
    parking.push_back(n);
    taken[n] = 1;
    for (NodeId m : conflicts.node_conflicts[n]) taken[m] = 1;
  }
  for (NodeId n : order) {  // more AGVs than spread-out places: share what is left
    if (static_cast<int>(parking.size()) >= s.fleet.count) break;
    if (std::find(parking.begin(), parking.end(), n) == parking.end()) parking.push_back(n);
  }

  // Cargo on each level's board: goods_per_level boxes side by side.
  for (const ShelfType& t : s.shelf_types) {
    std::vector<double> tops;
    for (int k = 0; k < t.levels; ++k) tops.push_back(0.08 + k * (t.size.z - 0.08) / t.levels + 0.04);
    level_tops.push_back(tops);
    const int n = std::max(1, t.goods_per_level);
    const double gap = (t.size.z - 0.08) / t.levels - 0.04;
    const Vec3 size{0.8 * t.size.x / n, 0.7 * t.size.y, std::min(0.6 * gap, 0.45)};
    cargo_size.push_back(size);
    std::vector<CargoSlot> slots;
    for (int k = 0; k < t.levels; ++k)
      for (int i = 0; i < t.goods_per_level; ++i)
        slots.push_back({{(i + 0.5) * t.size.x / n - 0.5 * t.size.x, 0.0, tops[k] + 0.5 * size.z + 0.002}});
    cargo_slots.push_back(std::move(slots));
  }
  shelf_cells.resize(s.shelves.size());
  for (size_t i = 0; i < L.raster.owner.size(); ++i) {
    const int32_t o = L.raster.owner[i];
    if (o >= 0 && L.solids[o].kind == SolidKind::shelf) shelf_cells[L.solids[o].index].push_back(static_cast<uint32_t>(i));
  }

  for (size_t i = 0; i < s.stations.size(); ++i) {
    station_distances.push_back(gp.distances_from(gp.station_node[i]));
    if (s.stations[i].kind == StationKind::depot && depot_node == kNoNode) depot_node = gp.station_node[i];
    if (s.stations[i].kind == StationKind::drop_zone) drop_stations.push_back(static_cast<int>(i));
  }
  if (drop_stations.empty())
    for (size_t i = 0; i < s.stations.size(); ++i)
      if (s.stations[i].kind == StationKind::depot) drop_stations.push_back(static_cast<int>(i));
  for (const Shelf& sh : s.shelves) total_goods_value += s.type_of(sh).goods() * s.type_of(sh).good_value;
}

namespace {
Vec2 point_on(const OpEdge& ed, const std::vector<double>& arc, NodeId from, double along, double* heading) {
  const double len = arc.back();
  double t = std::clamp(from == ed.a ? along : len - along, 0.0, len);
  size_t i = static_cast<size_t>(std::upper_bound(arc.begin(), arc.end(), t) - arc.begin());
  i = std::clamp<size_t>(i, 1, arc.size() - 1);
  const Vec2 a = ed.path[i - 1], b = ed.path[i];
  const double seg = arc[i] - arc[i - 1];
  const double u = seg > 0 ? (t - arc[i - 1]) / seg : 0.0;
  if (heading) {
    const Vec2 d = from == ed.a ? b - a : a - b;
    *heading = std::atan2(d.y, d.x);
  }
  return a + u * (b - a);
}

EdgeId between(const OperationGraph& g, NodeId a, NodeId b) {
  for (auto l = g.links_begin(a); l != g.links_end(a); ++l)
    if (l->node == b) return l->edge;
  return kNoEdge;
}
}  // namespace

Vec2 SimContext::keep_right_shift(EdgeId e, NodeId from, double along) const {
  const std::array<Vec2, 4>& k = keep_right[e];
  const size_t first = L.gp.edges[e].a == from ? 0 : 2;
  const double len = edge_length(e), t = len > 0 ? std::clamp(along / len, 0.0, 1.0) : 0.0;
  return (1 - t) * k[first] + t * k[first + 1];
}

Vec2 SimContext::edge_point(EdgeId e, NodeId from, double along, double* heading) const {
  return point_on(L.gp.edges[e], edge_arc[e], from, along, heading);
}

Vec2 SimContext::lane_point(EdgeId e, NodeId from, double along, double* heading) const {
  return point_on(L.lanes.g.edges[e], lane_arc[e], from, along, heading);
}

EdgeId SimContext::edge_between(NodeId a, NodeId b) const { return between(L.gp, a, b); }
EdgeId SimContext::lane_between(NodeId a, NodeId b) const { return between(L.lanes.g, a, b); }

bool SimContext::rect_hits_solid(Vec2 p, Vec2 size, double yaw, double depth) const {
  const Grid& g = L.raster.grid;
  const Vec2 half = rect_half_bounds(size, yaw);
  int x0, y0, x1, y1;
  g.cell_of(p - half, x0, y0);
  g.cell_of(p + half, x1, y1);
  int32_t last = -1;
  for (int y = std::max(y0, 0); y <= std::min(y1, g.ny - 1); ++y)
    for (int x = std::max(x0, 0); x <= std::min(x1, g.nx - 1); ++x) {
      const int32_t o = L.raster.owner[g.index(x, y)];
      if (o < 0 || o == last) continue;
      last = o;
      if (rect_penetrates(p, size, yaw, L.solids[static_cast<size_t>(o)].hull, depth)) return true;
    }
  return false;
}

}  // namespace wire::engine
