#include "engine/sim/reservation_table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace wire::engine {

ReservationConflicts reservation_conflicts(const OperationGraph& g, double clearance) {
  ReservationConflicts rc;
  const size_t nn = g.nodes.size(), ne = g.edges.size();
  // Nodes without edges (G' nodes inside two-lane corridors) are nowhere an
  // AGV can be: they conflict with nothing.
  const auto placed = [&](size_t n) { return g.degree(NodeId(n)) > 0; };
  rc.node_conflicts.resize(nn);
  for (size_t a = 0; a < nn; ++a)
    for (size_t b = a + 1; b < nn; ++b)
      if (placed(a) && placed(b) && distance(g.nodes[a].pos, g.nodes[b].pos) < clearance) {
        rc.node_conflicts[a].push_back(static_cast<NodeId>(b));
        rc.node_conflicts[b].push_back(static_cast<NodeId>(a));
      }
  rc.edge_near_nodes.resize(ne);
  for (size_t e = 0; e < ne; ++e) {
    const OpEdge& ed = g.edges[e];
    for (size_t n = 0; n < nn; ++n) {
      if (static_cast<NodeId>(n) == ed.a || static_cast<NodeId>(n) == ed.b || !placed(n)) continue;
      const Vec2 p = g.nodes[n].pos;
      double d = 1e300;
      for (size_t i = 1; i < ed.path.size(); ++i) d = std::min(d, point_segment_distance(p, ed.path[i - 1], ed.path[i]));
      if (d < clearance) rc.edge_near_nodes[e].push_back(static_cast<NodeId>(n));
    }
  }
  rc.node_near_edges.resize(nn);
  for (size_t e = 0; e < ne; ++e)
    for (NodeId n : rc.edge_near_nodes[e]) rc.node_near_edges[n].push_back(static_cast<EdgeId>(e));
  // Edge pairs: sample both paths every 0.1 m, boxes first.
  std::vector<std::vector<Vec2>> samples(ne);
  std::vector<std::array<double, 4>> box(ne);
  for (size_t e = 0; e < ne; ++e) {
    const auto& path = g.edges[e].path;
    box[e] = {1e300, 1e300, -1e300, -1e300};
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      const int n = std::max(1, static_cast<int>(std::ceil(distance(path[i], path[i + 1]) / 0.1)));
      for (int k = 0; k < n; ++k) samples[e].push_back(path[i] + (static_cast<double>(k) / n) * (path[i + 1] - path[i]));
    }
    samples[e].push_back(path.back());
    for (const Vec2& p : samples[e])
      box[e] = {std::min(box[e][0], p.x), std::min(box[e][1], p.y), std::max(box[e][2], p.x), std::max(box[e][3], p.y)};
  }
  rc.edge_conflicts.resize(ne);
  for (size_t e = 0; e < ne; ++e)
    for (size_t f = e + 1; f < ne; ++f) {
      if (box[e][0] > box[f][2] + clearance || box[f][0] > box[e][2] + clearance || box[e][1] > box[f][3] + clearance ||
          box[f][1] > box[e][3] + clearance)
        continue;
      const OpEdge &x = g.edges[e], &y = g.edges[f];
      NodeId shared;
      if (x.a == y.a || x.a == y.b) shared = x.a;
      if (x.b == y.a || x.b == y.b) shared = x.b;
      const Vec2 j = shared.valid() ? g.nodes[shared].pos : Vec2{1e300, 1e300};
      bool close = false;
      for (const Vec2& p : samples[e]) {
        for (const Vec2& q : samples[f])
          if (distance(p, q) < clearance && !(distance(p, j) < clearance && distance(q, j) < clearance)) {
            close = true;
            break;
          }
        if (close) break;
      }
      if (!close) continue;
      rc.edge_conflicts[e].push_back(EdgeId(f));
      rc.edge_conflicts[f].push_back(EdgeId(e));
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
    const size_t t = i / nn_;
    const NodeId n(static_cast<int32_t>(i % nn_));
    node_sum_[i] = Summary{};
    for (NodeId x : rc_->node_conflicts[n]) node_sum_[t * nn_ + x.index()] = Summary{};
    for (EdgeId e : rc_->node_blocks[n]) edge_sum_[t * ne_ + e.index()] = Summary{};
  }
  for (const uint32_t i : held_edges_) {
    edge_[i] = 0;
    const size_t t = i / ne_;
    const EdgeId e(static_cast<int32_t>(i % ne_));
    for (NodeId x : rc_->edge_near_nodes[e]) node_sum_[t * nn_ + x.index()] = Summary{};
    for (EdgeId f : rc_->edge_blocks[e]) edge_sum_[t * ne_ + f.index()] = Summary{};
  }
  held_nodes_.clear();
  held_edges_.clear();
}

void ReservationTable::hold_node(size_t t, NodeId n, int32_t who) {
  const size_t i = t * nn_ + n.index();
  const int32_t was = node_[i];
  if (was == who) return;
  node_[i] = who;
  if (was == 0) {
    held_nodes_.push_back(static_cast<uint32_t>(i));
    node_sum_[i].add(who);
    for (NodeId x : rc_->node_conflicts[n]) node_sum_[t * nn_ + x.index()].add(who);
    for (EdgeId e : rc_->node_blocks[n]) edge_sum_[t * ne_ + e.index()].add(who);
    return;
  }
  // Written over (rare): the summaries it fed are counted again.
  recount_node(t, n);
  for (NodeId x : rc_->node_conflicts[n]) recount_node(t, x);
  for (EdgeId e : rc_->node_blocks[n]) recount_edge(t, e);
}

void ReservationTable::hold_edge(size_t t, EdgeId e, int32_t who) {
  const size_t i = t * ne_ + e.index();
  const int32_t was = edge_[i];
  if (was == who) return;
  edge_[i] = who;
  if (was == 0) {
    held_edges_.push_back(static_cast<uint32_t>(i));
    for (NodeId x : rc_->edge_near_nodes[e]) node_sum_[t * nn_ + x.index()].add(who);
    for (EdgeId f : rc_->edge_blocks[e]) edge_sum_[t * ne_ + f.index()].add(who);
    return;
  }
  for (NodeId x : rc_->edge_near_nodes[e]) recount_node(t, x);
  for (EdgeId f : rc_->edge_blocks[e]) recount_edge(t, f);
}

void ReservationTable::recount_node(size_t t, NodeId n) {
  Summary s;
  const int32_t* row = node_.data() + t * nn_;
  if (row[n.index()] != 0) s.add(row[n.index()]);
  for (NodeId x : rc_->node_conflicts[n])
    if (row[x.index()] != 0) s.add(row[x.index()]);
  const int32_t* edges = edge_.data() + t * ne_;
  for (EdgeId e : rc_->node_near_edges[n])
    if (edges[e.index()] != 0) s.add(edges[e.index()]);
  node_sum_[t * nn_ + n.index()] = s;
}

void ReservationTable::recount_edge(size_t t, EdgeId e) {
  Summary s;
  const int32_t* nodes = node_.data() + t * nn_;
  const int32_t* edges = edge_.data() + t * ne_;
  for (NodeId x : rc_->edge_blockers[e])
    if (nodes[x.index()] != 0) s.add(nodes[x.index()]);
  for (EdgeId f : rc_->edge_blocking_edges[e])
    if (edges[f.index()] != 0) s.add(edges[f.index()]);
  edge_sum_[t * ne_ + e.index()] = s;
}

}  // namespace wire::engine
