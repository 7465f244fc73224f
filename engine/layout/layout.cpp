#include "engine/layout/layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <tuple>

namespace wire::engine {
namespace {

// Responders may be larger than AGVs: they start at the depot and must be able
// to get from there to the shelves.
// The fleet fits its layout where its footprint turns at every node of G'
// it drives through (where corridors meet, bend or end: turning in place;
// the lanes' own nodes are checked by build_lanes), and reaches every
// station and shelf both ways over the ways it fits (build_lanes leaves the
// others out). Otherwise refused, naming the narrowest place.
void check_fleet_fits(const Scenario& s, const Layout& L, const FootprintSweep& agv) {
  const LaneGraph& lanes = L.lanes;
  const OperationGraph& g = lanes.g;
  const Vec3 sz = s.fleet.size;
  const SourceLoc at = s.fleet.loc.line ? s.fleet.loc : SourceLoc{s.file, 0, 0};
  const std::string agvs = "AGVs of " + format_number(sz.x) + " x " + format_number(sz.y) + " m";
  const auto where = [&](const SweepHit& h) {
    return "(" + format_number(h.at.x) + ", " + format_number(h.at.y) + ") they would overlap " +
           (h.solid >= 0 ? describe_solid(s, L.solids[static_cast<size_t>(h.solid)]) : std::string("the floor's edge")) +
           " by " + format_metres(h.depth);
  };
  const auto toward = [&](EdgeId e, NodeId n) {  // the way's point next to n
    const OpEdge& ed = g.edges[e];
    return ed.a == n ? ed.path[1] : ed.path[ed.path.size() - 2];
  };
  SweepHit worst;
  int places = 0;
  for (size_t i = 0; i < L.gp.nodes.size(); ++i) {
    const NodeId n(i);
    const Vec2 p = g.nodes[n].pos;
    for (auto in = g.links_begin(n); in != g.links_end(n); ++in) {
      if (!lanes.drivable(in->edge, in->node)) continue;  // not a way into n
      for (auto out = g.links_begin(n); out != g.links_end(n); ++out) {
        if (out->edge == in->edge || !lanes.drivable(out->edge, n)) continue;  // backing out turns nothing
        const SweepHit h = agv.turn(p, heading(toward(in->edge, n), p), heading(p, toward(out->edge, n)));
        if (h.clear()) continue;
        ++places;
        if (h.depth > worst.depth) worst = h;
      }
    }
  }
  if (places > 0)
    throw InputError(at, "fleet.size", agvs + " cannot turn where their ways meet: at " + where(worst) +
                                           " (the narrowest of " + std::to_string(places) + " turns)");
  // Every station and shelf, to and from the first station, over what fits.
  if (lanes.station_node.empty()) return;
  const NodeId home = lanes.station_node[0];
  const NodeDistances back = distances_to(lanes, home);
  std::vector<NodeId> path;
  const auto unreachable = [&](NodeId n) {
    if (!std::isfinite(back[n])) return true;
    drive_path(lanes, home, n, path);
    return path.empty();
  };
  const auto refuse = [&](const std::string& what) {
    std::string why = lanes.ways_too_narrow > 0 ? "; the narrowest of the " + std::to_string(lanes.ways_too_narrow) +
                                                      " ways they do not fit: at " + where(lanes.narrowest)
                                                : std::string();
    throw InputError(at, "fleet.size", agvs + " cannot reach " + what + " from station '" + s.stations[0].id + "'" + why);
  };
  for (size_t i = 1; i < lanes.station_node.size(); ++i)
    if (unreachable(lanes.station_node[i])) refuse("station '" + s.stations[i].id + "'");
  for (size_t i = 0; i < lanes.shelf_node.size(); ++i)
    if (unreachable(lanes.shelf_node[i])) refuse("shelf '" + s.shelves[i].id + "'");
}

void check_responders(const Scenario& s, Layout& L) {
  const ResponderDef& r = s.responders;
  const double h = 0.5 * std::min(r.size.x, r.size.y);
  std::vector<uint8_t> free = free_mask(L.raster, h);
  const Grid& g = L.raster.grid;
  const Station* depot = nullptr;
  for (const Station& st : s.stations)
    if (st.kind == StationKind::depot) {
      depot = &st;
      break;
    }
  const SourceLoc at = r.loc.line ? r.loc : SourceLoc{s.file, 0, 0};
  const auto fail = [&](const std::string& msg) { throw InputError(at, "responders.size", msg); };
  const NodeId dn = L.gp.station_node[depot - s.stations.data()];
  int x, y;
  g.cell_of(L.gp.nodes[dn].pos, x, y);
  const size_t start = g.index(x, y);
  if (!free[start])
    fail("responders (" + format_metres(2 * h) + " wide) do not fit at depot '" + depot->id + "': the nearest solid is " +
         format_metres(L.raster.clearance[start]) + " from it");
  // Flood the responders' floor from the depot (4-connected: no corner cutting).
  L.responder_free.assign(free.size(), 0);
  std::vector<size_t> stack{start};
  L.responder_free[start] = 1;
  while (!stack.empty()) {
    const size_t i = stack.back();
    stack.pop_back();
    const int cx = g.cx(i), cy = g.cy(i);
    const int nx[4] = {cx + 1, cx - 1, cx, cx}, ny[4] = {cy, cy, cy + 1, cy - 1};
    for (int k = 0; k < 4; ++k) {
      if (!g.inside(nx[k], ny[k])) continue;
      const size_t j = g.index(nx[k], ny[k]);
      if (free[j] && !L.responder_free[j]) {
        L.responder_free[j] = 1;
        stack.push_back(j);
      }
    }
  }
  L.responder_reachable.assign(L.gp.nodes.size(), 0);
  bool any_shelf = s.shelves.empty();
  for (size_t n = 0; n < L.gp.nodes.size(); ++n) {
    g.cell_of(L.gp.nodes[n].pos, x, y);
    L.responder_reachable[n] = L.responder_free[g.index(x, y)];
    any_shelf |= L.responder_reachable[n] && !L.gp.nodes[n].shelves.empty();
  }
  if (!any_shelf)
    fail("responders (" + format_metres(2 * h) + " wide) cannot reach any shelf from depot '" + depot->id +
         "': every aisle is narrower than they are");
  // Some shelves out of reach: their incidents sit where responders cannot go.
  int cut_off = 0;
  for (NodeId n : L.gp.shelf_node) cut_off += !L.responder_reachable[n];
  if (cut_off > 0)
    L.warnings.push_back({at, "responders.size",
                          "responders (" + format_metres(2 * h) + " wide) cannot reach the access nodes of " +
                              std::to_string(cut_off) + " of " + std::to_string(L.gp.shelf_node.size()) +
                              " shelves from depot '" + depot->id +
                              "': incidents there, and cargo thrown into those aisles, are out of their reach (wire graph marks the nodes)"});
}

}  // namespace

PhysicalGraph build_physical_graph(const Scenario& s, const OperationGraph& gp) {
  PhysicalGraph G;
  std::vector<double> approach(s.shelves.size(), 1e300);
  for (const ShelfAccess& a : gp.access)
    if (a.node == gp.shelf_node[a.shelf]) approach[a.shelf] = std::min(approach[a.shelf], a.approach);
  std::vector<double> reach;  // per G node: distance from the area to its G' node
  std::map<NodeId, std::vector<int>> at;
  for (size_t i = 0; i < s.shelves.size(); ++i) {
    const ShelfType& t = s.type_of(s.shelves[i]);
    G.nodes.push_back({PhysNode::Kind::shelf, static_cast<int>(i), s.shelves[i].pos, double(t.goods()), gp.shelf_node[i]});
    reach.push_back(approach[i]);
    at[gp.shelf_node[i]].push_back(static_cast<int>(G.nodes.size() - 1));
  }
  for (size_t i = 0; i < s.stations.size(); ++i) {
    const NodeId n = gp.station_node[i];
    G.nodes.push_back({PhysNode::Kind::station, static_cast<int>(i), s.stations[i].pos, 0.0, n});
    reach.push_back(distance(s.stations[i].pos, gp.nodes[n].pos));
    at[n].push_back(static_cast<int>(G.nodes.size() - 1));
  }
  const auto connect = [&](int a, int b, double path) {
    G.edges.push_back({std::min(a, b), std::max(a, b), reach[a] + path + reach[b]});
  };
  // Key areas are neighbours when a G' path joins their nodes through nodes
  // that hold no key area, or when they share a node. Each node keeps its
  // nearest few such neighbours: a corridor lined with access spurs would
  // otherwise join every pair along it.
  constexpr int kMaxNeighbours = 6;
  NodeDistances dist(gp.nodes.size(), std::numeric_limits<double>::infinity());
  std::vector<NodeId> touched;
  for (const auto& [src, areas] : at) {
    for (size_t i = 0; i < areas.size(); ++i)
      for (size_t j = i + 1; j < areas.size(); ++j) connect(areas[i], areas[j], 0.0);
    using Item = std::pair<double, NodeId>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    for (NodeId t : touched) dist[t] = std::numeric_limits<double>::infinity();
    touched.clear();
    dist[src] = 0;
    touched.push_back(src);
    q.push({0, src});
    int found = 0;
    while (!q.empty() && found < kMaxNeighbours) {
      const auto [d, n] = q.top();
      q.pop();
      if (d > dist[n]) continue;
      if (n != src && at.count(n)) {
        for (int a : areas)
          for (int b : at.at(n)) connect(a, b, d);
        ++found;
        continue;
      }
      for (auto l = gp.links_begin(n); l != gp.links_end(n); ++l) {
        const double nd = d + gp.edges[l->edge].length;
        if (nd < dist[l->node]) {
          if (dist[l->node] == std::numeric_limits<double>::infinity()) touched.push_back(l->node);
          dist[l->node] = nd;
          q.push({nd, l->node});
        }
      }
    }
  }
  std::sort(G.edges.begin(), G.edges.end(), [](const PhysEdge& x, const PhysEdge& y) {
    return std::tie(x.a, x.b, x.d) < std::tie(y.a, y.b, y.d);
  });
  // Parallel paths between the same pair: keep the shortest.
  G.edges.erase(std::unique(G.edges.begin(), G.edges.end(),
                            [](const PhysEdge& x, const PhysEdge& y) { return x.a == y.a && x.b == y.b; }),
                G.edges.end());
  return G;
}

Layout derive_layout(const Scenario& s) {
  Layout L;
  L.solids = build_solids(s);
  L.raster = rasterise(s.floor.size, s.floor.raster, L.solids);
  L.agv_half_width = s.fleet.half_width();
  L.gp = build_operation_graph(s, L.solids, L.raster, L.agv_free);
  const FootprintSweep agv(L.solids, L.raster, s.floor.size, {s.fleet.size.x, s.fleet.size.y}, kAgvSolidMargin);
  L.lanes = build_lanes(s, L.gp, L.raster, L.agv_free, agv);
  check_fleet_fits(s, L, agv);
  L.g = build_physical_graph(s, L.gp);
  check_responders(s, L);
  return L;
}

}  // namespace wire::engine
