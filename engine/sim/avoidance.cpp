#include "engine/sim/avoidance.hpp"

#include <algorithm>
#include <cmath>

namespace wire::engine {

namespace {

constexpr double kSample = 0.05;  // m between footprints checked along a path

Vec2 responder_size(const SimContext& c) { return {c.s.responders.size.x, c.s.responders.size.y}; }

// The gap between an AGV's and a responder's footprints: their separation
// where they are near, else the cheaper bound by their half-diagonals (never
// below kFar, so far beyond any margin).
constexpr double kFar = 0.5;
struct Bodies {
  Vec2 agv, responder;  // extents
  double reach;         // the sum of their half-diagonals
  explicit Bodies(const SimContext& c)
      : agv{c.s.fleet.size.x, c.s.fleet.size.y},
        responder{c.s.responders.size.x, c.s.responders.size.y},
        reach(c.agv_half_diagonal + c.responder_half_diagonal) {}
  double gap(Vec2 pa, double ya, Vec2 pr, double yr) const {
    const Vec2 d = pa - pr;
    const double far = reach + kFar;
    if (d.x * d.x + d.y * d.y >= far * far) return std::sqrt(d.x * d.x + d.y * d.y) - reach;
    return -rect_penetration(pa, agv, ya, pr, responder, yr);
  }
};

// Gap between the AGV footprints along lane edge e (driven from `from`,
// from `along0` to its end) and a responder footprint; stops early once
// below `floor`.
double sweep_gap(const SimContext& c, const Bodies& b, EdgeId e, NodeId from, double along0, Vec2 p, double yaw, double floor) {
  // Far from the whole edge: the bound will do.
  const auto& path = c.L.lanes.g.edges[e].path;
  double near = 1e300;
  for (size_t k = 1; k < path.size(); ++k) near = std::min(near, point_segment_distance(p, path[k - 1], path[k]));
  if (near - b.reach >= kFar) return near - b.reach;
  const double len = c.lane_length(e);
  double best = 1e300;
  for (double s = std::clamp(along0, 0.0, len);; s = std::min(len, s + kSample)) {
    double heading = 0;
    const Vec2 q = c.lane_point(e, from, s, &heading);
    best = std::min(best, b.gap(q, heading, p, yaw));
    if (best < floor || s >= len) break;
  }
  return best;
}

// Distance from q to the footprint of extent `size` at (p, yaw).
double point_rect_distance(Vec2 q, Vec2 p, Vec2 size, double yaw) {
  const Vec2 l = rotate(q - p, -yaw);
  const double dx = std::max(0.0, std::abs(l.x) - 0.5 * size.x), dy = std::max(0.0, std::abs(l.y) - 0.5 * size.y);
  return std::hypot(dx, dy);
}

// The lane edges an AGV drives next: its own, then the one it holds past it.
void ways_ahead(const SimState& st, size_t i, EdgeId& e1, NodeId& from1, double& along1, EdgeId& e2, NodeId& from2) {
  const Agv& a = st.agvs[i];
  e1 = a.place.edge;
  from1 = a.place.from;
  along1 = a.place.along;
  e2 = kNoEdge;
  from2 = a.place.to;
  if (!a.next_ready) return;  // (before the first round there is no plan to read)
  const std::vector<Visit>& plan = st.traffic.visits(i);
  const size_t k = static_cast<size_t>(a.visit) + 1;
  if (k < plan.size()) e2 = plan[k].via;
}

}  // namespace

double gap_to_agv(const SimContext& c, const SimState& st, size_t i, Vec2 p, double yaw) {
  const Bodies b(c);
  const Agv& a = st.agvs[i];
  double best = b.gap(a.pos, a.yaw, p, yaw);
  // Standing (at a node, or stopped on its edge by a failure), it claims
  // its footprint only: it sets off only onto a way that is clear.
  if (a.place.at_node() || a.speed <= 0) return best;
  EdgeId e1, e2;
  NodeId from1, from2;
  double along1;
  ways_ahead(st, i, e1, from1, along1, e2, from2);
  if (!e2.valid() && distance(a.pos, p) > c.lane_length(e1) - along1 + b.reach + kFar) return best;  // too far to reach p
  best = std::min(best, sweep_gap(c, b, e1, from1, along1, p, yaw, -1e300));
  if (e2.valid()) best = std::min(best, sweep_gap(c, b, e2, from2, 0, p, yaw, -1e300));
  return best;
}

double gap_to_agvs(const SimContext& c, const SimState& st, Vec2 p, double yaw) {
  double best = 1e300;
  for (size_t i = 0; i < st.agvs.size(); ++i) best = std::min(best, gap_to_agv(c, st, i, p, yaw));
  return best;
}

namespace {
// Whether every AGV footprint along lane edge e (from `along` on) clears every responder.
bool clear_ahead(const SimContext& c, const SimState& st, EdgeId e, NodeId from, double along) {
  const Bodies b(c);
  for (const Responder& r : st.responders)
    if (sweep_gap(c, b, e, from, along, r.pos, r.yaw, kBodyMargin) < kBodyMargin) return false;
  return true;
}
}  // namespace

bool way_on_clear_of_responders(const SimContext& c, const SimState& st, size_t i) {
  EdgeId e1, e2;
  NodeId from1, from2;
  double along1;
  ways_ahead(st, i, e1, from1, along1, e2, from2);
  return clear_ahead(c, st, e1, from1, along1) && (!e2.valid() || clear_ahead(c, st, e2, from2, 0));
}

bool lane_edge_clear_of_responders(const SimContext& c, const SimState& st, EdgeId e, NodeId from) {
  return clear_ahead(c, st, e, from, 0);
}

bool footprint_clear_of_responders(const SimContext& c, const SimState& st, Vec2 p, double yaw) {
  const Bodies b(c);
  for (const Responder& r : st.responders)
    if (b.gap(p, yaw, r.pos, r.yaw) < kBodyMargin) return false;
  return true;
}

bool lane_node_near_responder(const SimContext& c, const Responder& r, NodeId n) {
  return point_rect_distance(c.L.lanes.g.nodes[n].pos, r.pos, responder_size(c), r.yaw) <
         c.agv_half_diagonal + kBodyMargin;
}

bool lane_edge_near_responder(const SimContext& c, const Responder& r, EdgeId e) {
  const auto& path = c.L.lanes.g.edges[e].path;
  const double reach = c.agv_half_diagonal + kBodyMargin;
  for (size_t k = 1; k < path.size(); ++k) {
    const double len = distance(path[k - 1], path[k]);
    if (point_segment_distance(r.pos, path[k - 1], path[k]) > reach + c.responder_half_diagonal) continue;
    for (double s = 0; s <= len + 1e-9; s += kSample)
      if (point_rect_distance(path[k - 1] + (len > 0 ? s / len : 0.0) * (path[k] - path[k - 1]), r.pos, responder_size(c), r.yaw) < reach)
        return true;
  }
  return false;
}

bool agv_stands_at(const SimContext& c, const SimState& st, NodeId n) {
  if (c.in_two_lanes[n]) return false;  // it passes in its own lane
  const Vec2 p = c.L.gp.nodes[n].pos;
  const double reach = c.agv_half_diagonal + c.responder_half_diagonal;
  for (const Agv& a : st.agvs)
    if (a.speed == 0 && distance(a.pos, p) < reach) return true;
  return false;
}

void responder_way(const SimContext& c, const Responder& r, std::vector<Vec2>& out) {
  out.assign(1, r.pos);
  EdgeId e = r.place.edge;
  NodeId from = r.place.from;
  double along = r.place.along;
  if (r.place.at_node()) {
    e = c.edge_between(r.place.from, r.action.target);
    along = 0;
  } else if (r.action.target == r.place.from) {  // turning back
    from = r.place.to;
    along = c.edge_length(e) - r.place.along;
  }
  if (!e.valid()) return;
  const double len = c.edge_length(e);
  for (double s = along;; s = std::min(len, s + kSample)) {
    out.push_back(c.edge_point(e, from, s) + c.keep_right_shift(e, from, s));
    if (s >= len) break;
  }
}

void mark_near_way(const SimContext& c, const std::vector<Vec2>& way, std::vector<uint8_t>& nodes, std::vector<uint8_t>& edges,
                   std::vector<NodeId>& near_nodes, std::vector<EdgeId>& near_edges) {
  const OperationGraph& g = c.L.lanes.g;
  const double reach = c.agv_half_diagonal + c.responder_half_diagonal + kBodyMargin;
  Vec2 lo = way.front(), hi = way.front();
  for (const Vec2& p : way) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  const auto near = [&](Vec2 q) {
    if (q.x < lo.x - reach || q.y < lo.y - reach || q.x > hi.x + reach || q.y > hi.y + reach) return false;
    for (const Vec2& p : way)
      if (distance(p, q) < reach) return true;
    return false;
  };
  c.lane_index.query(lo, hi, reach, near_nodes, near_edges);
  for (NodeId n : near_nodes) nodes[n.index()] |= near(g.nodes[n].pos);
  for (EdgeId id : near_edges) {
    const size_t e = id.index();
    if (edges[e]) continue;
    const auto& path = g.edges[e].path;
    for (size_t k = 1; k < path.size() && !edges[e]; ++k) {
      const double len = distance(path[k - 1], path[k]);
      for (double s = 0; s <= len + 1e-9 && !edges[e]; s += kSample)
        edges[e] = near(path[k - 1] + (len > 0 ? s / len : 0.0) * (path[k] - path[k - 1]));
    }
  }
}

}  // namespace wire::engine
