#include "engine/sim/traffic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wire::engine {

namespace {
constexpr int kFar = std::numeric_limits<int>::max() / 4;
constexpr int32_t kNearFlag = 1 << 30;  // an at_node_ entry for passing near a node, not visiting it
}  // namespace

ReservationConflicts reservation_conflicts(const OperationGraph& g, double clearance) {
  ReservationConflicts rc;
  const size_t nn = g.nodes.size(), ne = g.edges.size();
  rc.node_conflicts.resize(nn);
  for (size_t a = 0; a < nn; ++a)
    for (size_t b = a + 1; b < nn; ++b)
      if (distance(g.nodes[a].pos, g.nodes[b].pos) < clearance) {
        rc.node_conflicts[a].push_back(static_cast<NodeId>(b));
        rc.node_conflicts[b].push_back(static_cast<NodeId>(a));
      }
  rc.edge_near_nodes.resize(ne);
  for (size_t e = 0; e < ne; ++e) {
    const OpEdge& ed = g.edges[e];
    for (size_t n = 0; n < nn; ++n) {
      if (static_cast<NodeId>(n) == ed.a || static_cast<NodeId>(n) == ed.b) continue;
      const Vec2 p = g.nodes[n].pos;
      double d = 1e300;
      for (size_t i = 1; i < ed.path.size(); ++i) d = std::min(d, point_segment_distance(p, ed.path[i - 1], ed.path[i]));
      if (d < clearance) rc.edge_near_nodes[e].push_back(static_cast<NodeId>(n));
    }
  }
  rc.node_near_edges.resize(nn);
  for (size_t e = 0; e < ne; ++e)
    for (NodeId n : rc.edge_near_nodes[e]) rc.node_near_edges[n].push_back(static_cast<EdgeId>(e));
  return rc;
}

TrafficMap make_traffic_map(const OperationGraph& g, const ReservationConflicts& rc, double speed, double accel,
                            double step, int window) {
  TrafficMap m;
  m.g = &g;
  m.conflicts = &rc;
  m.step = step;
  m.window = window;
  m.steps.resize(g.edges.size());
  // At cruising speed; an AGV that stops and starts again is late by
  // speed/accel on the plan, which the dependency graph absorbs.
  (void)accel;
  for (size_t e = 0; e < g.edges.size(); ++e)
    m.steps[e] = std::max(1, static_cast<int>(std::ceil(g.edges[e].length / (speed * step) - 1e-9)));
  return m;
}

const std::vector<int>& TrafficPlanner::field(const TrafficMap& m, NodeId goal) {
  for (Field& f : fields_)
    if (f.goal == goal && f.version == version_) return f.steps;

  // Fields last while the closures do (a few dozen goals at most).
  if (fields_.size() >= 256 || (!fields_.empty() && fields_.front().version != version_)) fields_.clear();
  if (fields_.capacity() < 256) fields_.reserve(256);  // references stay valid until the next clear
  fields_.emplace_back();
  Field* slot = &fields_.back();
  slot->goal = goal;
  slot->version = version_;
  const OperationGraph& g = *m.g;
  std::vector<int>& d = slot->steps;
  d.assign(g.nodes.size(), kFar);
  if (closed_node_[goal.index()]) return d;
  d[goal.index()] = 0;
  std::vector<std::pair<int, int32_t>> heap{{0, goal.value()}};
  const auto later = [](const std::pair<int, int32_t>& a, const std::pair<int, int32_t>& b) { return a > b; };
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), later);
    const auto [dn, n] = heap.back();
    heap.pop_back();
    if (dn > d[static_cast<size_t>(n)]) continue;
    for (auto l = g.links_begin(NodeId(n)); l != g.links_end(NodeId(n)); ++l) {
      if (closed_node_[l->node.index()] || closed_edge_[l->edge.index()]) continue;
      const int nd = dn + m.steps[l->edge];
      if (nd < d[l->node.index()]) {
        d[l->node.index()] = nd;
        heap.push_back({nd, l->node.value()});
        std::push_heap(heap.begin(), heap.end(), later);
      }
    }
  }
  return d;
}

int TrafficPlanner::steps_to(const TrafficMap& m, NodeId goal, NodeId n) { return field(m, goal)[n.index()]; }

bool TrafficPlanner::free_at(const TrafficMap& m, NodeId n, int t, int me) const {
  const size_t nn = m.g->nodes.size();
  if (closed_node_[n.index()]) return false;
  if (forbid_)
    for (const Forbid& f : *forbid_)
      if (f.node == n && t >= f.t0 && t <= f.t1) return false;
  if (ignore_reservations_) return true;
  const int32_t* row = res_.data() + static_cast<size_t>(t) * nn;
  const auto ok = [&](NodeId x) { return row[x.index()] == 0 || row[x.index()] == me + 1; };
  if (!ok(n)) return false;
  for (NodeId x : m.conflicts->node_conflicts[n])
    if (!ok(x)) return false;
  return true;
}

bool TrafficPlanner::edge_free(const TrafficMap& m, NodeId from, NodeId to, EdgeId e, int t0, int t1, int me) const {
  if (closed_edge_[e.index()] || closed_node_[to.index()]) return false;
  for (int t = t0; t <= t1; ++t) {
    if (!free_at(m, from, t, me) || !free_at(m, to, t, me)) return false;
    for (NodeId x : m.conflicts->edge_near_nodes[e])
      if (!free_at(m, x, t, me)) return false;
  }
  return true;
}

bool TrafficPlanner::search(const TrafficMap& m, size_t me, const TrafficAgent& a) {
  ++stats_.searches;
  const int W = m.window;
  const size_t nn = m.g->nodes.size();
  const int id = static_cast<int>(me);
  std::vector<Visit>& plan = plans_[me];
  plan.clear();
  // The part it is committed to: the rest of its edge, then its handling.
  const int t_at = std::min(a.arrive, W);
  const int t0 = std::min(a.arrive + a.busy, W);
  for (int t = 0; t <= t0; ++t)
    if (!free_at(m, a.at, t, id) || (a.left.valid() && t <= t_at && !free_at(m, a.left, t, id))) return false;
  NodeId goal = a.goal.valid() ? a.goal : a.at;
  const std::vector<int>* h = &field(m, goal);
  if ((*h)[a.at.index()] >= kFar) {  // cut off from its goal: it waits where it is
    goal = a.at;
    h = &field(m, goal);
    if ((*h)[a.at.index()] >= kFar) h = nullptr;  // standing on a closed place itself
  }
  const auto hv = [&](NodeId n) { return h ? (*h)[n.index()] : 0; };
  const size_t states = nn * static_cast<size_t>(W + 1);
  if (stamp_.size() < states) {
    stamp_.assign(states, 0);
    parent_.assign(states, -1);
  }
  if (++generation_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    generation_ = 1;
  }
  const auto later = [](const Open& x, const Open& y) {
    if (x.f != y.f) return x.f > y.f;
    if (x.t != y.t) return x.t < y.t;  // deeper first
    return x.state > y.state;
  };
  heap_.clear();
  const auto push = [&](NodeId n, int t, int32_t from) {
    const int32_t s = static_cast<int32_t>(static_cast<size_t>(t) * nn + n.index());
    if (stamp_[static_cast<size_t>(s)] == generation_) return;
    stamp_[static_cast<size_t>(s)] = generation_;
    parent_[static_cast<size_t>(s)] = from;
    const int f = t + (n == goal ? 0 : hv(n));
    heap_.push_back({f, t, s});
    std::push_heap(heap_.begin(), heap_.end(), later);
  };
  push(a.at, t0, -1);
  int32_t found = -1;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const Open o = heap_.back();
    heap_.pop_back();
    ++stats_.expansions;
    const NodeId n(static_cast<int32_t>(static_cast<size_t>(o.state) % nn));
    const int t = o.t;
    if (t >= W) {
      found = o.state;
      break;
    }
    if (n == goal) {
      bool stays = true;
      for (int s = t + 1; s <= W && stays; ++s) stays = free_at(m, n, s, id);
      if (stays) {
        found = o.state;
        break;
      }
    }
    if (free_at(m, n, t + 1, id)) push(n, t + 1, o.state);
    for (auto l = m.g->links_begin(n); l != m.g->links_end(n); ++l) {
      if (h && (*h)[l->node.index()] >= kFar) continue;
      const int t1 = std::min(t + m.steps[l->edge], W);
      if (edge_free(m, n, l->node, l->edge, t, t1, id)) push(l->node, t1, o.state);
    }
  }
  if (found < 0) return false;
  {
    const NodeId fn(static_cast<int32_t>(static_cast<size_t>(found) % nn));
    const int ft = static_cast<int>(static_cast<size_t>(found) / nn);
    last_cost_ = fn == goal ? ft : W + hv(fn);
  }
  // The states back to the start, then visits: a new one at each move.
  trail_.clear();
  for (int32_t s = found; s >= 0; s = parent_[static_cast<size_t>(s)]) trail_.push_back(s);
  std::reverse(trail_.begin(), trail_.end());
  plan.push_back({a.at, a.edge, 0, t_at, W});
  for (size_t k = 1; k < trail_.size(); ++k) {
    const NodeId prev(static_cast<int32_t>(static_cast<size_t>(trail_[k - 1]) % nn));
    const NodeId cur(static_cast<int32_t>(static_cast<size_t>(trail_[k]) % nn));
    const int tp = static_cast<int>(static_cast<size_t>(trail_[k - 1]) / nn);
    const int tc = static_cast<int>(static_cast<size_t>(trail_[k]) / nn);
    if (cur == prev) continue;  // a wait
    EdgeId via;
    for (auto l = m.g->links_begin(prev); l != m.g->links_end(prev); ++l)
      if (l->node == cur) via = l->edge;
    plan.back().end = tc;
    plan.push_back({cur, via, tp, tc, W});
  }
  return true;
}

void TrafficPlanner::reserve(const TrafficMap& m, size_t me) {
  const size_t nn = m.g->nodes.size();
  const int32_t v = static_cast<int32_t>(me) + 1;
  const auto put = [&](NodeId n, int t0, int t1) {
    for (int t = std::max(t0, 0); t <= std::min(t1, m.window); ++t) res_[static_cast<size_t>(t) * nn + n.index()] = v;
  };
  for (const Visit& x : plans_[me]) {
    put(x.node, x.start, x.end);
    if (x.via.valid())
      for (NodeId near : m.conflicts->edge_near_nodes[x.via]) put(near, x.start, x.arrive);
  }
}

void TrafficPlanner::reserve_all(const TrafficMap& m, const std::vector<uint8_t>& planned) {
  std::fill(res_.begin(), res_.end(), 0);
  for (size_t i = 0; i < planned.size(); ++i)
    if (planned[i]) reserve(m, i);
}

namespace {

// Where and when a plan occupies places: (node, first step, last step).
template <class Span>
void spans_of(const TrafficMap& m, const std::vector<Visit>& plan, std::vector<Span>& out) {
  out.clear();
  for (const Visit& v : plan) {
    out.push_back({v.node, v.start, v.end});
    if (v.via.valid())
      for (NodeId x : m.conflicts->edge_near_nodes[v.via]) out.push_back({x, v.start, v.arrive});
  }
}

bool touching(const TrafficMap& m, NodeId a, NodeId b) {
  if (a == b) return true;
  const auto& c = m.conflicts->node_conflicts[a];
  return std::find(c.begin(), c.end(), b) != c.end();
}

}  // namespace

// The earliest step at which the plans of x and y occupy touching places,
// and those places; false when they never do.
bool TrafficPlanner::first_conflict(const TrafficMap& m, size_t x, size_t y, int& t, int& t_end, NodeId& px, NodeId& py) {
  spans_of(m, plans_[x], spans_a_);
  spans_of(m, plans_[y], spans_b_);
  t = kFar;
  for (const Span& a : spans_a_)
    for (const Span& b : spans_b_) {
      const int lo = std::max(a.t0, b.t0), hi = std::min(a.t1, b.t1);
      if (lo > hi || lo >= t || !touching(m, a.node, b.node)) continue;
      t = lo;
      t_end = hi;
      px = a.node;
      py = b.node;
    }
  return t < kFar;
}

// Conflict-based search (Sharon et al. 2015) over the window for a small
// group, around everyone else's reservations: finds the plans where one of
// them has to step aside or wait for another, which planning one after the
// other cannot.
bool TrafficPlanner::repair(const TrafficMap& m, const std::vector<TrafficAgent>& agents, const std::vector<size_t>& group) {
  struct Ct {
    std::vector<std::vector<Forbid>> forbid;  // per member
    std::vector<std::vector<Visit>> plans;
    std::vector<int> costs;
    int cost = 0;
  };
  const size_t g = group.size();
  std::vector<Ct> nodes;
  nodes.reserve(kRepairNodes);
  Ct root;
  root.forbid.resize(g);
  root.plans.resize(g);
  root.costs.resize(g);
  for (size_t k = 0; k < g; ++k) {
    if (!search(m, group[k], agents[group[k]])) return false;
    root.plans[k] = plans_[group[k]];
    root.costs[k] = last_cost_;
    root.cost += last_cost_;
  }
  nodes.push_back(std::move(root));
  std::vector<size_t> open{0};
  while (!open.empty() && nodes.size() < kRepairNodes) {
    // Cheapest first; ties by age (deterministic).
    size_t best = 0;
    for (size_t k = 1; k < open.size(); ++k)
      if (nodes[open[k]].cost < nodes[open[best]].cost) best = k;
    const size_t cur = open[best];
    open.erase(open.begin() + static_cast<std::ptrdiff_t>(best));
    for (size_t k = 0; k < g; ++k) plans_[group[k]] = nodes[cur].plans[k];
    int t = kFar, ct = 0, t_end = 0, ct_end = 0;
    size_t ca = 0, cb = 0;
    NodeId pa, pb;
    for (size_t a = 0; a < g; ++a)
      for (size_t b = a + 1; b < g; ++b) {
        NodeId xa, xb;
        if (first_conflict(m, group[a], group[b], ct, ct_end, xa, xb) && ct < t) {
          t = ct;
          t_end = ct_end;
          ca = a;
          cb = b;
          pa = xa;
          pb = xb;
        }
      }
    if (t == kFar) {
      ++stats_.repairs;
      return true;  // plans_ hold the solution
    }
    for (int side = 0; side < 2; ++side) {
      const size_t k = side == 0 ? ca : cb;
      Ct child = nodes[cur];
      // Not there while they overlap (a range, not one step: a corridor
      // meeting would take one branch per step otherwise).
      child.forbid[k].push_back({side == 0 ? pa : pb, t, t_end});
      forbid_ = &child.forbid[k];
      const bool ok = search(m, group[k], agents[group[k]]);
      forbid_ = nullptr;
      if (!ok) continue;
      child.plans[k] = plans_[group[k]];
      child.cost += last_cost_ - child.costs[k];
      child.costs[k] = last_cost_;
      nodes.push_back(std::move(child));
      open.push_back(nodes.size() - 1);
    }
  }
  return false;
}

void TrafficPlanner::plan(const TrafficMap& m, const std::vector<TrafficAgent>& agents, OperationGraph::NodeFilter open_node,
                          OperationGraph::EdgeFilter open_edge) {
  ++stats_.plans;
  const OperationGraph& g = *m.g;
  const size_t nn = g.nodes.size(), ne = g.edges.size(), na = agents.size();
  const int W = m.window;
  // Static closures: fallen cargo, fire, stopped AGVs and what they touch.
  std::vector<uint8_t> cn(nn, 0), ce(ne, 0);
  for (size_t n = 0; n < nn; ++n)
    if (open_node && !open_node(NodeId(n))) cn[n] = 1;
  for (size_t e = 0; e < ne; ++e)
    if (open_edge && !open_edge(EdgeId(e))) ce[e] = 1;
  const auto close_near = [&](NodeId n) {
    cn[n.index()] = 1;
    for (NodeId x : m.conflicts->node_conflicts[n]) cn[x.index()] = 1;
    for (EdgeId e : m.conflicts->node_near_edges[n]) ce[e.index()] = 1;
  };
  for (const TrafficAgent& a : agents) {
    if (!a.fixed) continue;
    close_near(a.at);
    if (a.left.valid()) close_near(a.left);
    if (a.edge.valid()) {
      ce[a.edge.index()] = 1;
      for (NodeId x : m.conflicts->edge_near_nodes[a.edge]) cn[x.index()] = 1;
    }
  }
  if (cn != closed_node_ || ce != closed_edge_) {
    closed_node_ = std::move(cn);
    closed_edge_ = std::move(ce);
    ++version_;
  }
  plans_.assign(na, {});
  // Committed AGVs (on an edge, handling) first, then by rank.
  order_.clear();
  for (size_t i = 0; i < na; ++i)
    if (!agents[i].fixed) order_.push_back(i);
  const auto committed = [&](size_t i) { return agents[i].arrive > 0 || agents[i].busy > 0; };
  std::stable_sort(order_.begin(), order_.end(), [&](size_t x, size_t y) {
    if (committed(x) != committed(y)) return committed(x);
    return agents[x].rank < agents[y].rank;
  });
  res_.assign(nn * static_cast<size_t>(W + 1), 0);
  std::vector<uint8_t> planned(na, 0);
  const auto stand = [&](size_t i) {
    ++stats_.fallbacks;
    const TrafficAgent& a = agents[i];
    plans_[i].assign(1, {a.at, a.edge, 0, std::min(a.arrive, W), W});
  };
  for (size_t i : order_) {
    if (search(m, i, agents[i])) {
      reserve(m, i);
      planned[i] = 1;
      continue;
    }
    // Who is in its way: those planned before whose places its own best
    // plan, made as if it were alone, runs into.
    std::vector<size_t> group{i};
    {
      ignore_reservations_ = true;
      const bool alone = search(m, i, agents[i]);
      ignore_reservations_ = false;
      if (alone) {
        int t, t_end;
        NodeId pa, pb;
        for (size_t j : order_) {
          if (group.size() >= kRepairGroup) break;
          if (j == i || !planned[j]) continue;
          if (first_conflict(m, i, j, t, t_end, pa, pb)) group.push_back(j);
        }
      }
    }
    if (group.size() > 1) {
      std::vector<std::vector<Visit>> before;
      for (size_t j : group) before.push_back(plans_[j]);
      for (size_t j : group) planned[j] = 0;
      reserve_all(m, planned);
      const bool ok = repair(m, agents, group);
      if (!ok)
        for (size_t k = 0; k < group.size(); ++k) plans_[group[k]] = before[k];
      for (size_t j : group) planned[j] = 1;
      if (!ok) stand(i);
      reserve_all(m, planned);
      continue;
    }
    stand(i);
    reserve(m, i);
    planned[i] = 1;
  }
  for (size_t i = 0; i < na; ++i)
    if (agents[i].fixed) plans_[i].assign(1, {agents[i].at, agents[i].edge, 0, 0, W});
  // The dependency graph: per node, who visits or passes it, in plan order.
  at_node_.assign(nn, {});
  for (size_t i = 0; i < na; ++i) {
    if (agents[i].left.valid()) at_node_[agents[i].left.index()].push_back({static_cast<int32_t>(i), kNearFlag | 0});
    for (size_t k = 0; k < plans_[i].size(); ++k) {
      const Visit& x = plans_[i][k];
      at_node_[x.node.index()].push_back({static_cast<int32_t>(i), static_cast<int32_t>(k)});
      if (x.via.valid())
        for (NodeId near : m.conflicts->edge_near_nodes[x.via])
          at_node_[near.index()].push_back({static_cast<int32_t>(i), kNearFlag | static_cast<int32_t>(k)});
    }
  }
  rank_pos_.assign(na, static_cast<int>(na));
  for (size_t k = 0; k < order_.size(); ++k) rank_pos_[order_[k]] = static_cast<int>(k);
}

bool TrafficPlanner::may_start(const TrafficMap& m, size_t agent, size_t k, const std::vector<int>& progress) const {
  const Visit& v = plans_[agent][k];
  // Plan order: by start; where starts tie, where an AGV is now (its visit
  // 0) comes first, then planning order.
  const auto before = [&](size_t j, int l, const Visit& w) {
    if (w.start != v.start) return w.start < v.start;
    if ((l == 0) != (k == 0)) return l == 0;
    return rank_pos_[j] < rank_pos_[agent];
  };
  const auto clear = [&](NodeId n) {
    for (const auto& [j32, code] : at_node_[n.index()]) {
      const size_t j = static_cast<size_t>(j32);
      if (j == agent) continue;
      const bool near = (code & kNearFlag) != 0;
      const int l = code & ~kNearFlag;
      const Visit& w = plans_[j][static_cast<size_t>(l)];
      if (!before(j, l, w)) continue;
      // Done: past the node (arrived at its next visit), or past the edge it drove near it.
      const bool done = near ? progress[j] >= l : progress[j] > l;
      if (!done) return false;
    }
    return true;
  };
  if (!clear(v.node)) return false;
  for (NodeId x : m.conflicts->node_conflicts[v.node])
    if (!clear(x)) return false;
  if (v.via.valid())
    for (NodeId x : m.conflicts->edge_near_nodes[v.via])
      if (!clear(x)) return false;
  return true;
}

}  // namespace wire::engine
