#include "engine/sim/reservation_table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "engine/layout/sweep.hpp"
#include "engine/sim/lane_index.hpp"

namespace wire::engine {

namespace {

// Where an AGV may be: a rectangle of extent `ext` turned by `yaw`, grown by
// `round` all round (a circle when the extent is 0).
struct Shape {
  Vec2 c;
  double reach = 0, round = 0;  // reach: from c, at most
  std::array<Vec2, 4> corners;  // the rectangle's, kept: each is met many times
  Vec2 axis;                    // its x axis
  Shape(Vec2 centre, Vec2 ext, double yaw, double grown)
      : c(centre), reach(0.5 * norm(ext) + grown), round(grown), corners(rect_corners(centre, ext, yaw)),
        axis(rotate({1, 0}, yaw)) {}
};
using Shapes = std::vector<Shape>;

// A rectangle turned half round is itself, and an AGV may back out (as the
// lanes' sweeps have it, sweep.cpp): the least turn between two headings'
// footprints is at most a right angle.
double turn_between(double from, double to) { return std::remainder(to - from, M_PI); }
constexpr double kStraight = 1e-3;       // rad: less is no turn
constexpr double kTurnStep = M_PI / 36;  // rad: a turn's footprints 5° apart (their corners' chords miss < 1 mm)

// The footprints of the rule and the margin they keep.
struct Footprints {
  Vec2 size;            // the AGV's (0: a circle of `turn` everywhere)
  double turn = 0;      // radius of what it sweeps turning in place
  double margin = 0;

  bool rect() const { return size.x > 0; }
  Shape any_way(Vec2 p) const { return {p, {0, 0}, 0, turn}; }
  Shape facing(Vec2 p, double heading) const { return rect() ? Shape{p, size, heading, 0} : any_way(p); }
  // Driving from p to q, facing along (centred on `at`, their middle unless told).
  Shape along(Vec2 p, Vec2 q) const { return along(p, q, 0.5 * (p + q)); }
  Shape along(Vec2 p, Vec2 q, Vec2 at) const {
    const Vec2 d = q - p;
    const double yaw = std::atan2(d.y, d.x);
    if (!rect()) return {at, {norm(d), 0}, yaw, turn};
    return {at, {norm(d) + size.x, size.y}, yaw, 0};
  }
  // Turning in place at p from one heading to another.
  void turning(Vec2 p, double from, double to, Shapes& out) const {
    if (!rect()) return out.push_back(any_way(p));
    const double by = turn_between(from, to);
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(by) / kTurnStep)));
    for (int k = 0; k <= n; ++k) out.push_back(facing(p, from + by * k / n));
  }
  bool touch(const Shape& a, const Shape& b) const {
    if (distance(a.c, b.c) >= a.reach + b.reach + margin) return false;
    const double apart = margin + a.round + b.round;
    return rect_distance(a.corners, a.axis, b.corners, b.axis, apart) < apart;
  }
  bool touch(const Shapes& a, const Shape& b) const {
    return std::any_of(a.begin(), a.end(), [&](const Shape& x) { return touch(x, b); });
  }
  bool touch(const Shapes& a, const Shapes& b) const {
    return std::any_of(b.begin(), b.end(), [&](const Shape& y) { return touch(a, y); });
  }
};

// Every way an AGV may face on node n: along each edge there, and turning
// from any of them to any other (in the way it came in to the way on, or to
// the lane's heading when it stops: operations.cpp, lane_heading).
Shapes node_shapes(const Footprints& f, const OperationGraph& g, NodeId n) {
  const Vec2 p = g.nodes[n].pos;
  if (!f.rect()) return {f.any_way(p)};
  std::vector<double> ways;
  for (auto l = g.links_begin(n); l != g.links_end(n); ++l) {
    const auto& path = g.edges[l->edge].path;
    ways.push_back(g.edges[l->edge].a == n ? heading(path[0], path[1]) : heading(path.back(), path[path.size() - 2]));
  }
  Shapes out;
  for (size_t i = 0; i < ways.size(); ++i) {
    out.push_back(f.facing(p, ways[i]));
    for (size_t j = 0; j < i; ++j)
      if (std::abs(turn_between(ways[j], ways[i])) > kStraight) f.turning(p, ways[j], ways[i], out);
  }
  return out;
}

// An edge's inner part: a piece per straight run of its path, the turn at
// each bend.
Shapes edge_sweep(const Footprints& f, const std::vector<Vec2>& path) {
  Shapes out;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    if (i > 0) {
      const double a = heading(path[i - 1], path[i]), b = heading(path[i], path[i + 1]);
      if (std::abs(turn_between(a, b)) > kStraight) f.turning(path[i], a, b, out);
    }
    out.push_back(f.along(path[i], path[i + 1]));
  }
  return out;
}

// The same as footprints along it every 0.1 m, each stretched over its step,
// and the turns at the bends; `along` gets each one's distance from end a.
Shapes edge_samples(const Footprints& f, const std::vector<Vec2>& path, std::vector<double>& along) {
  Shapes out;
  along.clear();
  double run = 0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    if (i > 0) {
      const double a = heading(path[i - 1], path[i]), b = heading(path[i], path[i + 1]);
      if (std::abs(turn_between(a, b)) > kStraight) f.turning(path[i], a, b, out);
      along.resize(out.size(), run);
    }
    const double len = distance(path[i], path[i + 1]);
    const int n = std::max(1, static_cast<int>(std::ceil(len / 0.1)));
    for (int k = 0; k < n; ++k) {
      // Centred on the sample, reaching half a step either way.
      const Vec2 p = path[i] + (static_cast<double>(k) / n) * (path[i + 1] - path[i]);
      out.push_back(f.along(p, path[i] + (static_cast<double>(k + 1) / n) * (path[i + 1] - path[i]), p));
      along.push_back(run + len * k / n);
    }
    run += len;
  }
  out.push_back(f.facing(path.back(), heading(path[path.size() - 2], path.back())));
  along.push_back(run);
  return out;
}

std::array<double, 4> bounds(const Shapes& shapes) {
  std::array<double, 4> b = {1e300, 1e300, -1e300, -1e300};
  for (const Shape& s : shapes) {
    const double r = s.reach;
    b = {std::min(b[0], s.c.x - r), std::min(b[1], s.c.y - r), std::max(b[2], s.c.x + r), std::max(b[3], s.c.y + r)};
  }
  return b;
}
bool apart(const std::array<double, 4>& a, const std::array<double, 4>& b, double margin) {
  return a[0] > b[2] + margin || b[0] > a[2] + margin || a[1] > b[3] + margin || b[1] > a[3] + margin;
}

ReservationConflicts conflicts_of(const OperationGraph& g, const Footprints& f) {
  ReservationConflicts rc;
  const size_t nn = g.nodes.size(), ne = g.edges.size();
  // Nodes without edges (G' nodes inside two-lane corridors) are nowhere an
  // AGV can be: they conflict with nothing.
  const auto placed = [&](size_t n) { return g.degree(NodeId(n)) > 0; };
  std::vector<Shapes> node(nn);
  std::vector<std::array<double, 4>> node_box(nn);
  double node_reach = 0;
  for (size_t n = 0; n < nn; ++n) {
    if (!placed(n)) continue;
    node[n] = node_shapes(f, g, NodeId(n));
    node_box[n] = bounds(node[n]);
    for (const Shape& s : node[n]) node_reach = std::max(node_reach, s.reach);
  }
  std::vector<Shapes> sweep(ne), samples(ne);
  std::vector<std::vector<double>> along(ne);
  std::vector<std::array<double, 4>> box(ne);
  double sample_reach = 0;
  for (size_t e = 0; e < ne; ++e) {
    sweep[e] = edge_sweep(f, g.edges[e].path);
    samples[e] = edge_samples(f, g.edges[e].path, along[e]);
    box[e] = bounds(samples[e]);
    for (const Shape& s : samples[e]) sample_reach = std::max(sample_reach, s.reach);
  }
  // Only what lies near can conflict: candidates from a grid, in id order
  // (the lists come out as a walk over every pair would give them).
  const LaneIndex index(g);
  std::vector<NodeId> near_nodes;
  std::vector<EdgeId> near_edges;
  rc.node_conflicts.resize(nn);
  for (size_t a = 0; a < nn; ++a) {
    if (!placed(a)) continue;
    index.query(g.nodes[a].pos, g.nodes[a].pos, 2 * node_reach + f.margin, near_nodes, near_edges);
    for (NodeId b : near_nodes)
      if (b.index() > a && placed(b.index()) && f.touch(node[a], node[b.index()])) {
        rc.node_conflicts[a].push_back(b);
        rc.node_conflicts[b].push_back(static_cast<NodeId>(a));
      }
  }
  // And near an edge: nodes, and edges whose paths' boxes come within both
  // footprints' reach.
  std::vector<std::vector<EdgeId>> edge_candidates(ne);
  rc.edge_near_nodes.resize(ne);
  for (size_t e = 0; e < ne; ++e) {
    const OpEdge& ed = g.edges[e];
    index.query({box[e][0], box[e][1]}, {box[e][2], box[e][3]}, std::max(node_reach, sample_reach) + f.margin, near_nodes,
                edge_candidates[e]);
    for (NodeId n : near_nodes) {
      if (n == ed.a || n == ed.b || !placed(n.index())) continue;
      if (!apart(box[e], node_box[n.index()], f.margin) && f.touch(sweep[e], node[n.index()]))
        rc.edge_near_nodes[e].push_back(n);
    }
  }
  rc.node_near_edges.resize(nn);
  for (size_t e = 0; e < ne; ++e)
    for (NodeId n : rc.edge_near_nodes[e]) rc.node_near_edges[n].push_back(static_cast<EdgeId>(e));
  // Edge pairs: sample against sample, boxes first. Two AGVs within
  // `release` of an end both edges share both hold that node (one driving
  // to it, one that left it: operations.cpp lets it go that far on), so the
  // node keeps them apart there.
  const double release = 2 * f.turn + f.margin;
  rc.edge_conflicts.resize(ne);
  for (size_t e = 0; e < ne; ++e)
    for (EdgeId candidate : edge_candidates[e]) {
      const size_t o = candidate.index();
      if (o <= e || apart(box[e], box[o], f.margin)) continue;
      const OpEdge &x = g.edges[e], &y = g.edges[o];
      NodeId shared;
      if (x.a == y.a || x.a == y.b) shared = x.a;
      if (x.b == y.a || x.b == y.b) shared = x.b;
      const auto near_shared = [&](const OpEdge& ed, const std::vector<double>& at, size_t i) {
        return shared.valid() && (ed.a == shared ? at[i] : at.back() - at[i]) <= release;
      };
      bool close = false;
      for (size_t i = 0; i < samples[e].size() && !close; ++i) {
        const bool near_e = near_shared(x, along[e], i);
        for (size_t k = 0; k < samples[o].size() && !close; ++k)
          close = f.touch(samples[e][i], samples[o][k]) && !(near_e && near_shared(y, along[o], k));
      }
      if (!close) continue;
      rc.edge_conflicts[e].push_back(EdgeId(o));
      rc.edge_conflicts[o].push_back(EdgeId(e));
    }
  // What keeps an AGV off an edge (the rule in the header), gathered once.
  rc.edge_blockers.resize(ne);
  rc.node_blocks.resize(nn);
  rc.edge_blocking_edges.resize(ne);
  rc.edge_blocks.resize(ne);
  std::vector<uint8_t> in(nn, 0), in_edge(ne, 0);
  for (size_t e = 0; e < ne; ++e) {
    const OpEdge& ed = g.edges[e];
    std::vector<NodeId>& b = rc.edge_blockers[EdgeId(e)];
    const auto add = [&](NodeId x) {
      if (!in[x.index()]) in[x.index()] = 1, b.push_back(x);
    };
    std::vector<EdgeId>& be = rc.edge_blocking_edges[EdgeId(e)];
    const auto add_edge = [&](EdgeId f) {
      if (!in_edge[f.index()]) in_edge[f.index()] = 1, be.push_back(f);
    };
    for (NodeId end : {ed.a, ed.b}) {
      add(end);
      for (NodeId y : rc.node_conflicts[end]) add(y);
      for (EdgeId f : rc.node_near_edges[end]) add_edge(f);
    }
    for (NodeId x : rc.edge_near_nodes[EdgeId(e)]) add(x);
    add_edge(EdgeId(e));
    for (EdgeId f : rc.edge_conflicts[EdgeId(e)]) add_edge(f);
    std::sort(b.begin(), b.end());
    std::sort(be.begin(), be.end());
    for (NodeId x : b) in[x.index()] = 0, rc.node_blocks[x].push_back(EdgeId(e));
    for (EdgeId f : be) in_edge[f.index()] = 0, rc.edge_blocks[f].push_back(EdgeId(e));
    // A summary counts its sources in 16 bits.
    if (b.size() + be.size() >= 0xffff)
      throw std::length_error("lane graph: too many places within the AGVs' clearance of one edge");
  }
  return rc;
}

}  // namespace

ReservationConflicts reservation_conflicts(const OperationGraph& g, Vec2 size, double margin) {
  return conflicts_of(g, {size, 0.5 * norm(size), margin});
}

ReservationConflicts reservation_conflicts(const OperationGraph& g, double clearance) {
  return conflicts_of(g, {{0, 0}, 0.5 * clearance, 0});
}

void ReservationTable::Summary::add(int32_t v) {
  if (held++ == 0) {
    holder = v;
    by_holder = 1;
  } else if (holder == v) {
    ++by_holder;
  }
}

void ReservationTable::reset(const ReservationConflicts& rc, size_t steps) {
  const size_t nn = rc.node_conflicts.size(), ne = rc.edge_conflicts.size();
  if (rc_ != &rc || nn != nn_ || ne != ne_ || steps != steps_) {
    rc_ = &rc;
    nn_ = nn, ne_ = ne, steps_ = steps;
    node_.assign(nn * steps, 0);
    edge_.assign(ne * steps, 0);
    node_sum_.assign(nn * steps, Summary{});
    edge_sum_.assign(ne * steps, Summary{});
    held_nodes_.clear();
    held_edges_.clear();
    return;
  }
  // Only what was held, and the summaries it fed.
  for (const uint32_t i : held_nodes_) {
    node_[i] = 0;
    const size_t t = i % steps_;
    const NodeId n(static_cast<int32_t>(i / steps_));
    node_sum_[i] = Summary{};
    for (NodeId x : rc_->node_conflicts[n]) node_sum_[at(x, t)] = Summary{};
    for (EdgeId e : rc_->node_blocks[n]) edge_sum_[at(e, t)] = Summary{};
  }
  for (const uint32_t i : held_edges_) {
    edge_[i] = 0;
    const size_t t = i % steps_;
    const EdgeId e(static_cast<int32_t>(i / steps_));
    for (NodeId x : rc_->edge_near_nodes[e]) node_sum_[at(x, t)] = Summary{};
    for (EdgeId f : rc_->edge_blocks[e]) edge_sum_[at(f, t)] = Summary{};
  }
  held_nodes_.clear();
  held_edges_.clear();
}

void ReservationTable::hold_node(size_t t, NodeId n, int32_t who) {
  const size_t i = at(n, t);
  const int32_t was = node_[i];
  if (was == who) return;
  node_[i] = who;
  if (was == 0) {
    held_nodes_.push_back(static_cast<uint32_t>(i));
    node_sum_[i].add(who);
    for (NodeId x : rc_->node_conflicts[n]) node_sum_[at(x, t)].add(who);
    for (EdgeId e : rc_->node_blocks[n]) edge_sum_[at(e, t)].add(who);
    return;
  }
  // Written over (rare): the summaries it fed are counted again.
  recount_node(t, n);
  for (NodeId x : rc_->node_conflicts[n]) recount_node(t, x);
  for (EdgeId e : rc_->node_blocks[n]) recount_edge(t, e);
}

void ReservationTable::hold_edge(size_t t, EdgeId e, int32_t who) {
  const size_t i = at(e, t);
  const int32_t was = edge_[i];
  if (was == who) return;
  edge_[i] = who;
  if (was == 0) {
    held_edges_.push_back(static_cast<uint32_t>(i));
    for (NodeId x : rc_->edge_near_nodes[e]) node_sum_[at(x, t)].add(who);
    for (EdgeId f : rc_->edge_blocks[e]) edge_sum_[at(f, t)].add(who);
    return;
  }
  for (NodeId x : rc_->edge_near_nodes[e]) recount_node(t, x);
  for (EdgeId f : rc_->edge_blocks[e]) recount_edge(t, f);
}

void ReservationTable::recount_node(size_t t, NodeId n) {
  Summary s;
  const auto add = [&](int32_t v) {
    if (v != 0) s.add(v);
  };
  add(node_[at(n, t)]);
  for (NodeId x : rc_->node_conflicts[n]) add(node_[at(x, t)]);
  for (EdgeId e : rc_->node_near_edges[n]) add(edge_[at(e, t)]);
  node_sum_[at(n, t)] = s;
}

void ReservationTable::recount_edge(size_t t, EdgeId e) {
  Summary s;
  const auto add = [&](int32_t v) {
    if (v != 0) s.add(v);
  };
  for (NodeId x : rc_->edge_blockers[e]) add(node_[at(x, t)]);
  for (EdgeId f : rc_->edge_blocking_edges[e]) add(edge_[at(f, t)]);
  edge_sum_[at(e, t)] = s;
}

}  // namespace wire::engine
