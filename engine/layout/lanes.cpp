#include "engine/layout/lanes.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace wire::engine {

double agv_clearance(const Scenario& s) { return std::hypot(s.fleet.size.x, s.fleet.size.y) + kAgvMargin; }

namespace {

// A station's spur: the one edge to a station that ends there.
bool is_spur(const OperationGraph& g, const OperationGraph::Link& l) {
  return (g.nodes[l.node].roles & kStation) && g.degree(l.node) == 1;
}

// A node's ways, its stations' spurs not counted: a corridor runs on
// through a node where a station's spur leaves it.
int through_degree(const OperationGraph& g, NodeId n) {
  int d = 0;
  for (auto l = g.links_begin(n); l != g.links_end(n); ++l) d += !is_spur(g, *l);
  return d;
}

// Within 0.15 m of its chord all along.
bool straight(const OpEdge& e) {
  for (const Vec2& q : e.path)
    if (point_segment_distance(q, e.path.front(), e.path.back()) >= 0.15) return false;
  return true;
}

// A corridor of G': a chain of nodes of degree 2 between two ends (junctions,
// dead ends), ends included, with the stations' spurs off its inner nodes.
struct Corridor {
  std::vector<NodeId> nodes;
  std::vector<EdgeId> edges;
  struct Spur {
    size_t at;  // index into nodes
    NodeId station;
    EdgeId edge;
  };
  std::vector<Spur> spurs;
};

std::vector<Corridor> corridors(const OperationGraph& g) {
  std::vector<Corridor> out;
  std::vector<uint8_t> used(g.edges.size(), 0);
  // Spurs belong to no corridor (a walk from a station would run on through).
  for (size_t n = 0; n < g.nodes.size(); ++n)
    for (auto l = g.links_begin(NodeId(n)); l != g.links_end(NodeId(n)); ++l)
      if (is_spur(g, *l)) used[l->edge.index()] = 1;
  for (size_t n = 0; n < g.nodes.size(); ++n) {
    const NodeId start(n);
    if (through_degree(g, start) == 2) continue;
    for (auto l = g.links_begin(start); l != g.links_end(start); ++l) {
      if (used[l->edge.index()]) continue;
      Corridor c;
      c.nodes.push_back(start);
      EdgeId via = l->edge;
      NodeId next = l->node;
      while (true) {
        used[via.index()] = 1;
        c.edges.push_back(via);
        c.nodes.push_back(next);
        if (through_degree(g, next) != 2 || next == start) break;
        const OperationGraph::Link* on = nullptr;
        for (auto o = g.links_begin(next); o != g.links_end(next); ++o) {
          if (is_spur(g, *o))
            c.spurs.push_back({c.nodes.size() - 1, o->node, o->edge});
          else if (o->edge != via)
            on = o;
        }
        if (!on) break;  // (a loop back onto its own edge: the corridor ends)
        via = on->edge;
        next = on->node;
      }
      out.push_back(std::move(c));
    }
  }
  return out;
}

// The pieces of a corridor between the nodes its stations' spurs leave
// from: corridors ending there, each spur a way of G' off their ends.
std::vector<Corridor> split_at_spurs(const Corridor& c) {
  std::vector<Corridor> out(1);
  out[0].nodes.push_back(c.nodes[0]);
  size_t next_spur = 0;
  for (size_t i = 1; i < c.nodes.size(); ++i) {
    out.back().edges.push_back(c.edges[i - 1]);
    out.back().nodes.push_back(c.nodes[i]);
    bool spur = false;
    for (; next_spur < c.spurs.size() && c.spurs[next_spur].at == i; ++next_spur) spur = true;
    if (spur && i + 1 < c.nodes.size()) out.push_back(Corridor{{c.nodes[i]}, {}, {}});
  }
  return out;
}

EdgeId add_edge(LaneGraph& L, NodeId a, NodeId b, bool one_way) {
  OpEdge e;
  e.a = a;
  e.b = b;
  e.path = {L.g.nodes[a].pos, L.g.nodes[b].pos};
  e.length = distance(e.path[0], e.path[1]);
  L.g.edges.push_back(std::move(e));
  L.one_way.push_back(one_way ? 1 : 0);
  return EdgeId(L.g.edges.size() - 1);
}

// Across a corridor at its inner node `at` (between `prev` and `next`): the
// right-hand direction for travel from prev to next, and the middle of the
// free floor (G' follows the raster's skeleton, up to a cell off it), where
// the lanes sit `offset` either side.
struct Across {
  Vec2 right;
  double middle = 0;
  Vec2 lane(Vec2 at, double offset, double side) const { return at + (middle + side * offset) * right; }
};

Across across(const OperationGraph& gp, const OccupancyRaster& r, const std::vector<uint8_t>& agv_free, NodeId prev, NodeId at,
              NodeId next, double offset) {
  Across a;
  Vec2 d = gp.nodes[next].pos - gp.nodes[prev].pos;
  const double len = std::hypot(d.x, d.y);
  if (len <= 0) return a;
  d = (1.0 / len) * d;
  a.right = {d.y, -d.x};
  const Vec2 p = gp.nodes[at].pos;
  const auto reach = [&](double dir) {
    double t = 0;
    while (t < offset + 0.5 && on_mask(r.grid, agv_free, p + (dir * (t + 0.02)) * a.right)) t += 0.02;
    return t;
  };
  a.middle = std::clamp(0.5 * (reach(1.0) - reach(-1.0)), -0.25, 0.25);
  return a;
}

}  // namespace

LaneGraph build_lanes(const Scenario& s, const OperationGraph& gp, const OccupancyRaster& r,
                      const std::vector<uint8_t>& agv_free, const FootprintSweep& agv) {
  LaneGraph L;
  L.g.nodes = gp.nodes;
  for (size_t n = 0; n < gp.nodes.size(); ++n) {
    L.gp_node.push_back(NodeId(n));
    L.gp_lane.push_back(NodeId(n));
  }
  // Lanes this far either side of the corridor's line: two AGVs on them
  // never come within their clearance.
  const double offset = 0.5 * agv_clearance(s) + 0.01;
  std::vector<uint8_t> kept(gp.edges.size(), 1);
  // Per G' node inside a two-lane corridor: its lane nodes (toward the
  // corridor's higher end, and back).
  std::vector<std::pair<NodeId, NodeId>> lane_of(gp.nodes.size());
  // Per G' node: the two-lane corridors ending there, each by the last node
  // of its lane coming in and the first of its lane going out (with the
  // nodes before and after them, for the headings).
  struct LaneEnd {
    NodeId in_from, in, out, out_to;
  };
  std::vector<std::vector<LaneEnd>> ends_at(gp.nodes.size());
  std::vector<NodeId> spur_lane;  // lane nodes a station's way leaves from
  // A station's spur becomes a way from the station to each lane beside it
  // that an AGV drives to and turns round on clear of solids (a corridor
  // whose spurs fit neither lane is taken in its pieces, below).
  const auto spur_fits = [&](NodeId station, Vec2 lane) {
    const Vec2 a = gp.nodes[station].pos;
    return segment_on_mask(r.grid, agv_free, a, lane, 0.1) && agv.drive(a, lane).clear() && agv.turn(lane, 0, 0.5 * M_PI).clear() &&
           agv.turn(lane, 0.5 * M_PI, M_PI).clear();
  };
  std::vector<Corridor> work = corridors(gp);
  // A corridor through stations' spurs that does not get two lanes is taken
  // again in its pieces between them.
  const auto one_lane = [&](const Corridor& c) {
    if (c.spurs.empty()) {
      ++L.one_lane_corridors;
      return;
    }
    for (Corridor& piece : split_at_spurs(c)) work.push_back(std::move(piece));
  };
  for (size_t w = 0; w < work.size(); ++w) {
    const Corridor c = work[w];  // (a copy: `work` may grow)
    const size_t k = c.nodes.size();
    if (k < 3 || c.nodes.front() == c.nodes.back()) {
      one_lane(c);
      continue;
    }
    std::vector<Across> at(k);
    for (size_t i = 1; i + 1 < k; ++i) at[i] = across(gp, r, agv_free, c.nodes[i - 1], c.nodes[i], c.nodes[i + 1], offset);
    const auto lane_point = [&](size_t i, double side) {
      const Vec2 p = gp.nodes[c.nodes[i]].pos;
      if (i == 0 || i + 1 == k) return p;
      return at[i].lane(p, offset, side);
    };
    // Straight runs between inner nodes only (the lanes are chords; at the
    // ends both lanes run straight to the same end node).
    bool wide = true;
    for (size_t i = 1; i + 2 < k; ++i) wide = wide && straight(gp.edges[c.edges[i]]);
    for (size_t i = 1; i + 1 < k && wide; ++i) {
      const Vec2 a = gp.nodes[c.nodes[i - 1]].pos, b = gp.nodes[c.nodes[i]].pos, d = gp.nodes[c.nodes[i + 1]].pos;
      const double turn = std::abs(std::atan2((b - a).x * (d - b).y - (b - a).y * (d - b).x, (b - a).x * (d - b).x + (b - a).y * (d - b).y));
      wide = turn < 1.05;  // 60 degrees: lanes offset at a sharper bend would cross
    }
    // Each lane on the AGVs' floor, and its footprint clear of solids along
    // it and through its bends (the raster's clearance is a cell coarse: a
    // lane 0.27 m from a shelf's end passed it, 8 cm too close).
    for (double side : {1.0, -1.0})
      for (size_t i = 0; i + 1 < k && wide; ++i) {
        const Vec2 a = lane_point(i, side), b = lane_point(i + 1, side);
        wide = segment_on_mask(r.grid, agv_free, a, b, 0.1) && agv.drive(a, b).clear() &&
               (i == 0 || agv.turn(a, heading(lane_point(i - 1, side), a), heading(a, b)).clear());
      }
    // Per spur and side (ahead, back): whether its way to that lane fits.
    std::vector<std::array<bool, 2>> spur_way(c.spurs.size());
    for (size_t q = 0; q < c.spurs.size() && wide; ++q) {
      for (int side = 0; side < 2; ++side)
        spur_way[q][side] = spur_fits(c.spurs[q].station, lane_point(c.spurs[q].at, side == 0 ? 1.0 : -1.0));
      wide = spur_way[q][0] || spur_way[q][1];
    }
    if (!wide) {
      one_lane(c);
      continue;
    }
    ++L.two_lane_corridors;
    for (EdgeId e : c.edges) kept[e.index()] = 0;
    // The lane nodes: copies of the inner nodes, moved to their lane.
    std::vector<NodeId> ahead(k), back(k);
    ahead[0] = back[0] = c.nodes[0];
    ahead[k - 1] = back[k - 1] = c.nodes[k - 1];
    for (size_t i = 1; i + 1 < k; ++i)
      for (int side = 0; side < 2; ++side) {
        OpNode n = gp.nodes[c.nodes[i]];
        n.pos = lane_point(i, side == 0 ? 1.0 : -1.0);
        L.g.nodes.push_back(n);
        L.gp_node.push_back(c.nodes[i]);
        (side == 0 ? ahead : back)[i] = NodeId(L.g.nodes.size() - 1);
      }
    for (size_t i = 1; i + 1 < k; ++i) {
      lane_of[c.nodes[i].index()] = {ahead[i], back[i]};
      L.g.nodes[c.nodes[i]].roles = 0;  // the corridor's own node: no longer driven
      L.gp_lane[c.nodes[i]] = c.nodes[0] < c.nodes[k - 1] ? ahead[i] : back[i];
    }
    for (size_t i = 0; i + 1 < k; ++i) {
      add_edge(L, ahead[i], ahead[i + 1], true);
      add_edge(L, back[i + 1], back[i], true);
    }
    for (size_t q = 0; q < c.spurs.size(); ++q) {
      const Corridor::Spur& sp = c.spurs[q];
      kept[sp.edge.index()] = 0;
      for (int side = 0; side < 2; ++side)
        if (spur_way[q][side]) {
          const NodeId lane = (side == 0 ? ahead : back)[sp.at];
          add_edge(L, sp.station, lane, false);
          spur_lane.push_back(lane);
        }
    }
    ends_at[c.nodes[0].index()].push_back({back[2], back[1], ahead[1], ahead[2]});
    ends_at[c.nodes[k - 1].index()].push_back({ahead[k - 3], ahead[k - 2], back[k - 2], back[k - 3]});
    // Crossings from lane to lane at every node, so a shelf on the far side
    // is a crossing away, not a lap round the block. An AGV turns in place
    // onto a crossing and off it (backing out where that is the shorter way
    // round): where turning square across would swing its corners into a
    // rack, the crossing runs on a slant to a node of the other lane one to
    // three on (the nearest that fits; in layout A's inner aisles two or three);
    // where none fits, there is none.
    const auto crossing_fits = [&](size_t i, size_t j) {
      const Vec2 a = L.g.nodes[ahead[i]].pos, b = L.g.nodes[back[j]].pos;
      const double across = heading(a, b);
      return agv.drive(a, b).clear() && agv.turn(a, heading(L.g.nodes[ahead[i - 1]].pos, a), across).clear() &&
             agv.turn(b, heading(L.g.nodes[back[j + 1]].pos, b), across).clear();
    };
    const auto cross = [&](size_t i, size_t j) {  // j: an inner node of the other lane
      if (j + 1 >= k || !crossing_fits(i, j)) return false;
      add_edge(L, ahead[i], back[j], false);
      return true;
    };
    for (size_t i = 1; i + 1 < k; ++i) {
      bool crossed = false;
      for (size_t d = 0; d <= 3 && !crossed; ++d) {
        crossed = cross(i, i + d);
        if (d > 0 && i > d) crossed = cross(i, i - d) || crossed;
      }
    }
  }
  // Where two-lane corridors meet, each lane coming in runs on to each lane
  // going out of another corridor by its own short cut, where the AGV's
  // footprint fits it and its turns, so that AGVs turning different ways
  // cross paths only where their footprints do, not all at one node (the
  // lanes still meet there too, for the ways of G' that end there).
  for (const std::vector<LaneEnd>& ends : ends_at)
    for (const LaneEnd& from : ends)
      for (const LaneEnd& to : ends) {
        if (&from == &to) continue;
        const Vec2 a = L.g.nodes[from.in].pos, b = L.g.nodes[to.out].pos;
        const double across = heading(a, b);
        if (segment_on_mask(r.grid, agv_free, a, b, 0.1) && agv.drive(a, b).clear() &&
            agv.turn(a, heading(L.g.nodes[from.in_from].pos, a), across).clear() &&
            agv.turn(b, across, heading(b, L.g.nodes[to.out_to].pos)).clear())
          add_edge(L, from.in, to.out, true);
      }
  // What stays of G': its edges outside two-lane corridors, two-way, where
  // the AGV's footprint, aligned with each piece of the way and turning
  // between them, stays clear (a spur to a face in a tight corner may fit
  // a responder's footprint and not an AGV's length).
  for (size_t e = 0; e < gp.edges.size(); ++e) {
    if (!kept[e]) continue;
    const std::vector<Vec2>& path = gp.edges[EdgeId(e)].path;
    SweepHit worst;
    for (size_t k = 0; k + 1 < path.size(); ++k) {
      const SweepHit d = agv.drive(path[k], path[k + 1]);
      if (d.depth > worst.depth) worst = d;
      if (k == 0) continue;
      const SweepHit t = agv.turn(path[k], heading(path[k - 1], path[k]), heading(path[k], path[k + 1]));
      if (t.depth > worst.depth) worst = t;
    }
    if (!worst.clear()) {
      ++L.ways_too_narrow;
      if (worst.depth > L.narrowest.depth) L.narrowest = worst;
      continue;
    }
    L.g.edges.push_back(gp.edges[EdgeId(e)]);
    L.one_way.push_back(0);
  }
  L.g.build_adjacency();
  L.junction.assign(L.g.nodes.size(), 0);
  // (A node inside a two-lane corridor is no longer driven; its lanes meet
  // a station's ways where its spur left it.)
  for (size_t n = 0; n < gp.nodes.size(); ++n) L.junction[n] = gp.degree(NodeId(n)) >= 3 && L.g.degree(NodeId(n)) > 0;
  for (NodeId n : spur_lane) L.junction[n.index()] = 1;
  // Where AGVs serve shelves and stations: a shelf inside a two-lane
  // corridor from the lane on its side.
  const auto nearer = [&](NodeId n, Vec2 p) {
    const auto [a, b] = lane_of[n.index()];
    if (!a.valid()) return n;
    return distance(L.g.nodes[a].pos, p) <= distance(L.g.nodes[b].pos, p) ? a : b;
  };
  // A shelf whose primary face AGVs cannot reach is served from another.
  L.shelf_node.resize(gp.shelf_node.size());
  for (size_t i = 0; i < gp.shelf_node.size(); ++i) L.shelf_node[i] = nearer(gp.shelf_node[i], s.shelves[i].pos);
  for (const ShelfAccess& a : gp.access) {
    NodeId& n = L.shelf_node[static_cast<size_t>(a.shelf)];
    if (L.g.degree(n) == 0) n = nearer(a.node, s.shelves[static_cast<size_t>(a.shelf)].pos);
  }
  L.station_node.resize(gp.station_node.size());
  for (size_t i = 0; i < gp.station_node.size(); ++i) L.station_node[i] = nearer(gp.station_node[i], s.stations[i].pos);
  return L;
}

void distances_to(const LaneGraph& lanes, NodeId to, NodeDistances& out, SearchScratch& scratch,
                  OperationGraph::Settled settled) {
  // Outward from `to`, each step taken backwards: from the neighbour toward n.
  const auto back = [&](NodeId, const OperationGraph::Link& l) { return lanes.drivable(l.edge, l.node); };
  lanes.g.distances_by(to, out, scratch, back, settled);
}

NodeDistances distances_to(const LaneGraph& lanes, NodeId to) {
  NodeDistances d;
  SearchScratch scratch;
  distances_to(lanes, to, d, scratch);
  return d;
}

void drive_path(const LaneGraph& lanes, NodeId from, NodeId to, std::vector<NodeId>& out, SearchScratch& scratch,
                OperationGraph::NodeFilter node_ok, OperationGraph::EdgeFilter edge_ok) {
  // The goal itself may be shut (its filter is for the way there).
  const auto ok = [&](NodeId n, const OperationGraph::Link& l) {
    return lanes.drivable(l.edge, n) && (!node_ok || l.node == to || node_ok(l.node)) && (!edge_ok || edge_ok(l.edge));
  };
  lanes.g.shortest_path_by(from, to, out, scratch, ok);
}

void drive_path(const LaneGraph& lanes, NodeId from, NodeId to, std::vector<NodeId>& out, OperationGraph::NodeFilter node_ok,
                OperationGraph::EdgeFilter edge_ok) {
  SearchScratch scratch;
  drive_path(lanes, from, to, out, scratch, node_ok, edge_ok);
}

}  // namespace wire::engine
