#include "engine/sim/traffic.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace wire::engine {

namespace {
constexpr int kFar = std::numeric_limits<int>::max() / 4;
constexpr int32_t kNearFlag = 1 << 30;  // an at_node_ entry for passing near a node, not visiting it
constexpr int32_t kLeftFlag = 1 << 29;  // for the node an AGV is leaving: still there until it arrives
}  // namespace

TrafficMap make_traffic_map(const OperationGraph& g, const ReservationConflicts& rc, const std::vector<uint8_t>* one_way,
                            const std::vector<uint8_t>* junctions, double speed, double step, int window) {
  if (g.nodes.size() >= (size_t{1} << kNodeBits) || window <= 0 || window >= (1 << kStepBits))
    throw std::invalid_argument("traffic: a lane graph of " + std::to_string(g.nodes.size()) + " nodes and a window of " +
                                std::to_string(window) + " steps is past the planner's " +
                                std::to_string((1 << kNodeBits) - 1) + " nodes and " + std::to_string((1 << kStepBits) - 1) +
                                " steps");
  TrafficMap m;
  m.g = &g;
  m.conflicts = &rc;
  m.one_way = one_way;
  m.step = step;
  m.window = window;
  m.steps.resize(g.edges.size());
  // At cruising speed; an AGV that stops and starts again is late by
  // speed/accel on the plan, which the dependency graph absorbs.
  for (size_t e = 0; e < g.edges.size(); ++e) {
    m.steps[e] = std::max(1, static_cast<int>(std::ceil(g.edges[e].length / (speed * step) - 1e-9)));
    m.max_steps = std::max(m.max_steps, m.steps[e]);
  }
  m.clear.assign(g.nodes.size(), 0);
  for (size_t n = 0; n < g.nodes.size(); ++n)
    if (junctions && (*junctions)[n]) {
      m.clear[n] = 1;
      for (NodeId x : rc.node_conflicts[NodeId(n)]) m.clear[x.index()] = 1;
      // and what stands close to the ways through it
      for (auto l = g.links_begin(NodeId(n)); l != g.links_end(NodeId(n)); ++l)
        for (NodeId x : rc.edge_near_nodes[l->edge]) m.clear[x.index()] = 1;
    }
  return m;
}

TrafficPlanner::Field& TrafficPlanner::field(const TrafficMap& m, NodeId goal) {
  // Looked up a few times per agent and round: by goal, not by a walk over the slots.
  const size_t nn = m.g->nodes.size();
  if (field_of_.size() != nn) field_of_.assign(nn, -1);
  const int32_t known = field_of_[goal.index()];
  if (known >= 0 && fields_[static_cast<size_t>(known)].goal == goal && fields_[static_cast<size_t>(known)].version == version_)
    return fields_[static_cast<size_t>(known)];

  // Fields last while the closures do (a few dozen goals at most); a stale
  // one's memory is reused. Slots never move: references stay valid.
  if (fields_.capacity() < kFields) fields_.reserve(kFields);
  Field* slot = nullptr;
  for (Field& f : fields_)
    if (f.version != version_) {
      slot = &f;
      break;
    }
  if (!slot && fields_.size() < kFields) slot = &fields_.emplace_back();
  if (!slot) slot = &fields_[next_field_++ % kFields];
  slot->goal = goal;
  slot->version = version_;
  field_of_[goal.index()] = static_cast<int32_t>(slot - fields_.data());
  Field& f = *slot;
  f.steps.assign(nn, kFar);
  // Steps are small whole numbers: a ring of max_steps + 1 buckets orders the nodes.
  f.ring.resize(static_cast<size_t>(m.max_steps) + 1);
  for (auto& b : f.ring) b.clear();
  f.next = 0;
  f.waiting = 0;
  if (closed_node_[goal.index()]) return f;
  f.steps[goal.index()] = 0;
  f.ring[0].push_back(goal.value());
  f.waiting = 1;
  return f;
}

// The buckets up to n's distance (or all, when it has no way to the goal):
// the same Dijkstra as in one go, done as far as asked. A search asks about
// the few hundred nodes round its AGV, not the hall's thousands.
int TrafficPlanner::grow(const TrafficMap& m, Field& f, NodeId target) {
  const OperationGraph& g = *m.g;
  const size_t ring = f.ring.size();
  std::vector<int>& d = f.steps;
  if (closed_node_[target.index()]) return kFar;  // never reached: no need to grow it all to know
  while (f.waiting > 0 && d[target.index()] >= f.next) {
    const int dn = f.next++;
    std::vector<int32_t>& bucket = f.ring[static_cast<size_t>(dn) % ring];
    f.waiting -= bucket.size();
    for (const int32_t n : bucket) {  // a bucket only grows by more than max_steps ahead of it: never itself
      if (d[static_cast<size_t>(n)] != dn) continue;
      for (auto l = g.links_begin(NodeId(n)); l != g.links_end(NodeId(n)); ++l) {
        if (closed_node_[l->node.index()] || closed_edge_[l->edge.index()] || !m.drivable(l->edge, l->node)) continue;
        const int nd = dn + m.steps[l->edge];
        if (nd < d[l->node.index()]) {
          d[l->node.index()] = nd;
          f.ring[static_cast<size_t>(nd) % ring].push_back(l->node.value());
          ++f.waiting;
        }
      }
    }
    bucket.clear();
  }
  return d[target.index()];
}

bool TrafficPlanner::free_at(const TrafficMap&, NodeId n, int t, int me) const {
  if (blocked_node_[n.index()]) return false;
  if (yield_node_ && t >= kYieldFrom && (*yield_node_)[n.index()]) return false;
  if (forbid_)
    for (const Forbid& f : *forbid_)
      if (f.node == n && t >= f.t0 && t <= f.t1) return false;
  if (ignore_reservations_) return true;
  return table_.node_free(static_cast<size_t>(t), n, me + 1);
}

// May `me` drive e from `from` over steps t0..t1: nothing closed at its ends
// or near it, no responder's way, no constraint, and by the reservations'
// rule (reservation_table.hpp) no one else keeping it off at any of those steps.
bool TrafficPlanner::edge_free(const TrafficMap& m, NodeId from, NodeId to, EdgeId e, int t0, int t1, int me) const {
  if (blocked_edge_[e.index()] || blocked_node_[to.index()] || !m.drivable(e, from)) return false;
  const uint8_t s = edge_static_[e.index()];
  if (s & kClosed) return false;
  if (t1 >= kYieldFrom && ((yield_node_ && (s & kYield)) || (yield_edge_ && (*yield_edge_)[e.index()]))) return false;
  if (forbid_)
    for (const Forbid& f : *forbid_) {
      if (std::max(t0, f.t0) > std::min(t1, f.t1)) continue;
      if (f.edge == e || f.node == from || f.node == to) return false;
      const auto& near = m.conflicts->edge_near_nodes[e];
      if (f.node.valid() && std::find(near.begin(), near.end(), f.node) != near.end()) return false;
    }
  if (ignore_reservations_) return true;
  for (int t = t0; t <= t1; ++t)
    if (!table_.edge_free(static_cast<size_t>(t), e, me + 1)) return false;
  return true;
}

bool TrafficPlanner::search(const TrafficMap& m, size_t me, const TrafficAgent& a) {
  ++stats_.searches;
  const int64_t expanded_before = stats_.expansions;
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
  // Nor can a group search's constraint on the edge it is driving be kept:
  // the plan came back the same, and the constraint tree grew one such
  // child per node to its limit (Traffic.AConstraintOnTheEdgeAnAgvIsDrivingEndsTheRepair).
  if (forbid_ && a.edge.valid())
    for (const Forbid& f : *forbid_)
      if (f.edge == a.edge && f.t0 <= t_at) return false;
  NodeId goal = a.goal.valid() ? a.goal : a.at;
  Field* h = &field(m, goal);
  if (dist(m, *h, a.at) >= kFar) {  // cut off from its goal: it waits where it is
    goal = a.at;
    h = &field(m, goal);
    if (dist(m, *h, a.at) >= kFar) h = nullptr;  // standing on a closed place itself
  }
  const auto hv = [&](NodeId n) { return h ? dist(m, *h, n) : 0; };
  // A plan may not end standing where others cross (a junction, and what
  // touches it): it would keep them waiting past the window. The rescued
  // AGV's may: its way is being cleared. With the cost above the window it
  // stood rather than move on to a junction, its rescue never ended, and the
  // jam hall stood still (Traffic.TheRescuedAgvMovesOnToAJunction).
  const int end_cost = static_cast<int32_t>(me) == rescued_ ? 0 : kKeepClear;
  const auto ending = [&](NodeId n) { return m.keep_clear(n) ? end_cost : 0; };
  // A state is (node, step), node-major: waiting is the next slot, and a
  // search's states cluster by place rather than spreading over the window.
  const size_t slots = static_cast<size_t>(W + 1), states = nn * slots;
  if (stamp_.size() < states) {
    stamp_.assign(states, 0);
    parent_.assign(states, -1);
    g_.assign(states, 0);
  }
  if (++generation_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    generation_ = 1;
  }
  // Cheapest first, then deeper (the later step), then the lower node, in one
  // integer compare: the order of the three-field compare it replaces.
  constexpr uint64_t kLast = (uint64_t{1} << kStepBits) - 1, kNodeMask = (uint64_t{1} << kNodeBits) - 1;
  const auto key = [&](int f, int t, NodeId n) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(f)) << (kStepBits + kNodeBits)) |
           ((kLast - static_cast<uint64_t>(t)) << kNodeBits) | static_cast<uint64_t>(n.value());
  };
  const auto later = [](const Open& x, const Open& y) { return x.key > y.key; };
  heap_.clear();
  // Cost, in quarter steps: time, a quarter more per move (an AGV with
  // nowhere to go stands, rather than pacing), double for waiting where
  // others cross.
  const auto push = [&](NodeId n, int t, int g, int32_t from) {
    const size_t s = n.index() * slots + static_cast<size_t>(t);
    if (stamp_[s] == generation_ && g >= g_[s]) return;
    stamp_[s] = generation_;
    g_[s] = g;
    parent_[s] = from;
    const int f = g + 4 * (n == goal ? 0 : hv(n) + (t >= W ? ending(n) : 0));
    heap_.push_back({key(f, t, n), g, static_cast<int32_t>(s)});
    std::push_heap(heap_.begin(), heap_.end(), later);
  };
  push(a.at, t0, 4 * t0, -1);
  int32_t found = -1;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const Open o = heap_.back();
    heap_.pop_back();
    if (o.g != g_[static_cast<size_t>(o.state)]) continue;  // a better way here came since
    ++stats_.expansions;
    const NodeId n(static_cast<int32_t>(o.key & kNodeMask));
    const int t = static_cast<int>(kLast - ((o.key >> kNodeBits) & kLast));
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
    // Waiting where others cross costs double.
    if (free_at(m, n, t + 1, id)) push(n, t + 1, o.g + (m.keep_clear(n) && n != goal ? 8 : 4), o.state);
    for (auto l = m.g->links_begin(n); l != m.g->links_end(n); ++l) {
      if (h && dist(m, *h, l->node) >= kFar) continue;
      const int d = m.steps[l->edge];
      const int t1 = std::min(t + d, W);
      if (edge_free(m, n, l->node, l->edge, t, t1, id)) push(l->node, t1, o.g + 4 * d + 1, o.state);
    }
  }
  if (found < 0) {
    ++stats_.failed;
    stats_.failed_expansions += stats_.expansions - expanded_before;
    return false;
  }
  const NodeId last(static_cast<int32_t>(static_cast<size_t>(found) / slots));
  last_cost_ = g_[static_cast<size_t>(found)] + 4 * (last == goal ? 0 : hv(last) + ending(last));
  // The states back to the start, then visits: a new one at each move.
  trail_.clear();
  for (int32_t s = found; s >= 0; s = parent_[static_cast<size_t>(s)]) trail_.push_back(s);
  std::reverse(trail_.begin(), trail_.end());
  plan.push_back({a.at, a.edge, 0, t_at, W});
  for (size_t k = 1; k < trail_.size(); ++k) {
    const NodeId prev(static_cast<int32_t>(static_cast<size_t>(trail_[k - 1]) / slots));
    const NodeId cur(static_cast<int32_t>(static_cast<size_t>(trail_[k]) / slots));
    const int tp = static_cast<int>(static_cast<size_t>(trail_[k - 1]) % slots);
    const int tc = static_cast<int>(static_cast<size_t>(trail_[k]) % slots);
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
  const int32_t v = static_cast<int32_t>(me) + 1;
  const auto put = [&](NodeId n, int t0, int t1) {
    for (int t = std::max(t0, 0); t <= std::min(t1, m.window); ++t) table_.hold_node(static_cast<size_t>(t), n, v);
  };
  for (const Visit& x : plans_[me]) {
    put(x.node, x.start, x.end);
    if (!x.via.valid()) continue;
    for (int t = std::max(x.start, 0); t <= std::min(x.arrive, m.window); ++t)
      table_.hold_edge(static_cast<size_t>(t), x.via, v);
  }
}

void TrafficPlanner::reserve_committed(const TrafficMap& m) {
  for (size_t i = 0; i < agents_->size(); ++i) {
    const TrafficAgent& a = (*agents_)[i];
    if (a.fixed) continue;
    const int32_t v = static_cast<int32_t>(i) + 1;
    for (int t = 0; t <= std::min(a.arrive + a.busy, m.window); ++t) table_.hold_node(static_cast<size_t>(t), a.at, v);
    if (a.left.valid())
      for (int t = 0; t <= std::min(a.arrive, m.window); ++t) table_.hold_node(static_cast<size_t>(t), a.left, v);
  }
}

void TrafficPlanner::reserve_all(const TrafficMap& m, const std::vector<uint8_t>& planned) {
  table_.reset(*m.conflicts, static_cast<size_t>(m.window) + 1);
  reserve_committed(m);
  for (size_t i = 0; i < planned.size(); ++i)
    if (planned[i]) reserve(m, i);
}

namespace {

// Where and when a plan occupies places: the nodes it visits and the edges
// it drives, each with its first and last step.
template <class Span>
void spans_of(const std::vector<Visit>& plan, std::vector<Span>& out) {
  out.clear();
  for (const Visit& v : plan) {
    out.push_back({v.node, kNoEdge, v.start, v.end});
    if (v.via.valid()) out.push_back({kNoNode, v.via, v.start, v.arrive});
  }
}

bool touching(const TrafficMap& m, NodeId a, NodeId b) {
  if (a == b) return true;
  const auto& c = m.conflicts->node_conflicts[a];
  return std::find(c.begin(), c.end(), b) != c.end();
}

bool touching(const TrafficMap& m, EdgeId a, EdgeId b) {
  if (a == b) return true;
  const auto& c = m.conflicts->edge_conflicts[a];
  return std::find(c.begin(), c.end(), b) != c.end();
}

// One stands near the edge the other drives.
bool touching(const TrafficMap& m, NodeId n, EdgeId e) {
  const auto& c = m.conflicts->edge_near_nodes[e];
  return std::find(c.begin(), c.end(), n) != c.end();
}

}  // namespace

// The earliest step at which the plans of x and y occupy touching places,
// and those places; false when they never do.
bool TrafficPlanner::first_conflict(const TrafficMap& m, size_t x, size_t y, int& t, int& t_end, Span& px, Span& py) {
  spans_of(plans_[x], spans_a_);
  spans_of(plans_[y], spans_b_);
  t = kFar;
  for (const Span& a : spans_a_)
    for (const Span& b : spans_b_) {
      const int lo = std::max(a.t0, b.t0), hi = std::min(a.t1, b.t1);
      if (lo > hi || lo >= t) continue;
      const bool touch = a.node.valid() ? (b.node.valid() ? touching(m, a.node, b.node) : touching(m, a.node, b.edge))
                                        : (b.node.valid() ? touching(m, b.node, a.edge) : touching(m, a.edge, b.edge));
      if (!touch) continue;
      t = lo;
      t_end = hi;
      px = a;
      py = b;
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
    Span pa{}, pb{};
    for (size_t a = 0; a < g; ++a)
      for (size_t b = a + 1; b < g; ++b) {
        Span xa{}, xb{};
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
      const Span& where = side == 0 ? pa : pb;
      child.forbid[k].push_back({where.node, where.edge, t, t_end});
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

// Plans agent i around everyone planned so far; when it finds no way, a
// group search with those in its way; failing that, it stands where it is.
void TrafficPlanner::plan_alone(const TrafficMap& m, const std::vector<TrafficAgent>& agents, size_t i,
                                std::vector<uint8_t>& planned, const std::vector<Forbid>* keep_off) {
  const auto stand = [&](size_t who) {
    ++stats_.fallbacks;
    const TrafficAgent& a = agents[who];
    plans_[who].assign(1, {a.at, a.edge, 0, std::min(a.arrive, m.window), m.window});
    stood_[who] = 1;
  };
  // Planned ahead of one whose way it stands in: off that one's place (and
  // off its own by when that one needs it) if it can.
  if (keep_off) {
    forbid_ = keep_off;
    const bool ok = search(m, i, agents[i]);
    forbid_ = nullptr;
    if (ok) {
      reserve(m, i);
      return;
    }
  }
  if (search(m, i, agents[i])) {
    reserve(m, i);
    return;
  }
  // No way out of a responder's way in time: better on as planned than stood
  // there (the responder waits; its way is asked again next round).
  if (yield_node_ || yield_edge_) {
    const auto* yn = yield_node_;
    const auto* ye = yield_edge_;
    yield_node_ = yield_edge_ = nullptr;
    const bool ok = search(m, i, agents[i]);
    yield_node_ = yn;
    yield_edge_ = ye;
    if (ok) {
      reserve(m, i);
      return;
    }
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
      Span pa{}, pb{};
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
    reserve_all(m, planned);
    if (ok) return;
  }
  // It stands where it is, this round, and plans ahead of the others in
  // the next. What runs into it waits for it: the dependency graph puts
  // where an AGV is now before anything planned there.
  stand(i);
  reserve(m, i);
}

// Its shortest way ahead, as if it were alone, as far as `limit` steps.
void TrafficPlanner::way_of(const TrafficMap& m, const TrafficAgent& a, std::vector<WayStep>& way, int limit) {
  way.clear();
  if (!a.goal.valid()) return;
  Field& h = field(m, a.goal);
  NodeId cur = a.at;
  int steps = a.arrive + a.busy;
  while (cur != a.goal && steps < limit) {
    const int here = dist(m, h, cur);
    if (here >= kFar) break;
    NodeId best;
    EdgeId via;
    int cost = 0;
    for (auto l = m.g->links_begin(cur); l != m.g->links_end(cur); ++l)
      if (m.drivable(l->edge, cur) && dist(m, h, l->node) + m.steps[l->edge] == here &&
          (!best.valid() || l->node < best)) {
        best = l->node;
        via = l->edge;
        cost = m.steps[l->edge];
      }
    if (!best.valid()) break;
    cur = best;
    steps += cost;
    way.push_back({via, cur, steps});
  }
}

// The nearest place `who` can drive to that is off the ways marked (on_way_),
// clear of junctions and of where others stand or are sent, without passing
// the rescued AGV or the one it makes way for (Dijkstra over steps); none
// when there is no such place. esc_path_ gets the nodes it drives through.
NodeId TrafficPlanner::escape_from(const TrafficMap& m, const std::vector<TrafficAgent>& agents, size_t who, size_t pusher) {
  const OperationGraph& g = *m.g;
  const size_t nn = g.nodes.size();
  // Only what the last search wrote is reset (a rescue sends up to 32 AGVs a
  // round over a lane graph of up to ~20,000 nodes).
  if (esc_dist_.size() != nn) {
    esc_dist_.assign(nn, kFar);
    esc_parent_.assign(nn, -1);
    near_rescued_.assign(nn, 0);
    esc_touched_.clear();
  }
  for (NodeId x : esc_touched_) {
    esc_dist_[x.index()] = kFar;
    esc_parent_[x.index()] = -1;
    near_rescued_[x.index()] = 0;
  }
  esc_touched_.clear();
  for (size_t k : {static_cast<size_t>(rescued_), pusher})
    for (NodeId x : {agents[k].at, agents[k].left})
      if (x.valid()) {
        near_rescued_[x.index()] = 1;
        esc_touched_.push_back(x);
        for (NodeId y : m.conflicts->node_conflicts[x]) {
          near_rescued_[y.index()] = 1;
          esc_touched_.push_back(y);
        }
      }
  esc_heap_.clear();
  esc_path_.clear();
  const NodeId from = agents[who].at;
  const auto later = [](const std::pair<int32_t, int32_t>& x, const std::pair<int32_t, int32_t>& y) { return x > y; };
  esc_dist_[from.index()] = 0;
  esc_touched_.push_back(from);
  esc_heap_.push_back({0, from.value()});
  while (!esc_heap_.empty()) {
    std::pop_heap(esc_heap_.begin(), esc_heap_.end(), later);
    const auto [d, n32] = esc_heap_.back();
    esc_heap_.pop_back();
    const NodeId n(n32);
    if (d != esc_dist_[n.index()]) continue;
    if (!on_way_[n.index()] && !m.keep_clear(n) && !taken_[n.index()]) {
      for (int32_t x = n.value(); x >= 0 && x != from.value(); x = esc_parent_[static_cast<size_t>(x)]) esc_path_.push_back(NodeId(x));
      return n;
    }
    for (auto l = g.links_begin(n); l != g.links_end(n); ++l) {
      const size_t x = l->node.index();
      if (!m.drivable(l->edge, n) || blocked_node_[x] || blocked_edge_[l->edge.index()] || near_rescued_[x]) continue;
      const int32_t nd = d + m.steps[l->edge];
      if (nd >= esc_dist_[x]) continue;
      esc_dist_[x] = nd;
      esc_parent_[x] = n.value();
      esc_touched_.push_back(l->node);
      esc_heap_.push_back({nd, l->node.value()});
      std::push_heap(esc_heap_.begin(), esc_heap_.end(), later);
    }
  }
  return kNoNode;
}

// A jam the window cannot see out of (two AGVs head on in a one-lane piece
// longer than the window, a cycle of AGVs each on the next one's way) is
// ended by seeing one AGV to its goal: the most senior with work that has
// stood kRescueAfter. Every AGV standing on its whole way (not bound where it
// is) is sent to the nearest place off that way it can reach without passing
// it, and those standing on that one's way out are sent on in turn (the push
// of push and swap, Luna & Bekris 2011). Each waits there until the rescued
// one has arrived. One that cannot get off the way (in a dead end beyond the
// rescued one) is rescued instead, so it leaves first. The rescued one plans
// first, then those it sends off.
void TrafficPlanner::rescue(const TrafficMap& m, std::vector<TrafficAgent>& agents) {
  const size_t na = agents.size(), nn = m.g->nodes.size();
  if (escape_.size() != na) {
    escape_.assign(na, kNoNode);
    passed_over_.assign(na, 0);
    rescued_ = -1;
  }
  sent_.resize(na);
  const auto end_rescue = [&] {
    rescued_ = -1;
    std::fill(escape_.begin(), escape_.end(), kNoNode);
  };
  const auto begin_rescue = [&](size_t i) {
    rescued_ = static_cast<int32_t>(i);
    rescued_goal_ = agents[i].goal;
    rescued_stood_ = agents[i].stood;
    ++stats_.rescues;
  };
  // Its goal cut off (fallen cargo, a stopped AGV on the only way): no
  // one's making way would get it there.
  const auto cut_off = [&](const TrafficAgent& a) { return !a.goal.valid() || dist(m, field(m, a.goal), a.at) >= kFar; };
  // One that has moved since its rescue was given up may be rescued again.
  for (size_t i = 0; i < na; ++i)
    if (agents[i].stood < kRescueAfter) passed_over_[i] = 0;
  if (rescued_ >= 0) {
    const TrafficAgent& a = agents[static_cast<size_t>(rescued_)];
    if (a.stood < rescued_stood_) rescued_stood_ = 0;  // it moved: counted from its new stand
    if (a.fixed || a.idle || a.goal != rescued_goal_ || (a.at == a.goal && a.arrive == 0) || cut_off(a)) {
      end_rescue();
    } else if (a.stood >= rescued_stood_ + kRescueFor) {
      // It has stood kRescueFor in its rescue without moving: the rescue
      // passes on to the next who has stood longest, rather than holding
      // every other AGV's for good (the jam hall stood still from t = 40 s when the
      // rescued AGV's plan would not move it: docs/model.md, "Why 25 steps jams it").
      passed_over_[static_cast<size_t>(rescued_)] = 1;
      ++stats_.abandoned;
      end_rescue();
    }
  }
  if (rescued_ < 0) {
    const auto pick = [&] {
      for (size_t i = 0; i < na; ++i) {
        const TrafficAgent& a = agents[i];
        if (passed_over_[i] || a.fixed || a.idle || a.stood < kRescueAfter || !a.goal.valid() || a.goal == a.at || cut_off(a))
          continue;
        if (rescued_ < 0 || a.rank < agents[static_cast<size_t>(rescued_)].rank) rescued_ = static_cast<int32_t>(i);
      }
    };
    pick();
    // Every one standing passed over: round again from the most senior.
    if (rescued_ < 0 && std::find(passed_over_.begin(), passed_over_.end(), 1) != passed_over_.end()) {
      std::fill(passed_over_.begin(), passed_over_.end(), 0);
      pick();
    }
    if (rescued_ < 0) return;
    begin_rescue(static_cast<size_t>(rescued_));
  }
  const auto mark = [&](std::vector<uint8_t>& v, NodeId n) {
    v[n.index()] = 1;
    for (NodeId x : m.conflicts->node_conflicts[n]) v[x.index()] = 1;
  };
  const auto standing = [&](size_t j) { return !agents[j].fixed && agents[j].arrive == 0 && agents[j].busy == 0; };
  for (int pass = 0; pass < 2; ++pass) {
    const size_t r = static_cast<size_t>(rescued_);
    const TrafficAgent& p = agents[r];
    on_way_.assign(nn, 0);
    for (NodeId x : {p.at, p.left})
      if (x.valid()) mark(on_way_, x);
    way_of(m, p, rescue_way_, kFar);
    for (const WayStep& w : rescue_way_) {
      mark(on_way_, w.node);
      for (NodeId x : m.conflicts->edge_near_nodes[w.edge]) on_way_[x.index()] = 1;
    }
    taken_.assign(nn, 0);
    for (size_t j = 0; j < na; ++j)
      if (j != r && agents[j].arrive == 0) taken_[agents[j].at.index()] = 1;
    // Those sent before who are there stay while it is off the way; the rest
    // standing on the way, or still on their way out, are sent from where they are.
    esc_queue_.clear();
    for (size_t j = 0; j < na; ++j) {
      NodeId& e = escape_[j];
      sent_[j] = e.valid();
      const bool there = e.valid() && agents[j].at == e && agents[j].arrive == 0;
      if (e.valid() && (!there || j == r || agents[j].fixed || on_way_[e.index()] || blocked_node_[e.index()])) e = kNoNode;
      if (e.valid())
        mark(taken_, e);
      else if (j != r && standing(j) && (sent_[j] || on_way_[agents[j].at.index()]))
        esc_queue_.push_back({j, r});
    }
    size_t swap = na;
    std::vector<uint8_t>& queued = queued_;
    queued.assign(na, 0);
    for (const auto& q : esc_queue_) queued[q.first] = 1;
    for (size_t k = 0; k < esc_queue_.size() && k < kEscapesAtMost; ++k) {
      // Named copies, not a structured binding: clang 14 cannot capture one in a lambda.
      const size_t j = esc_queue_[k].first;
      const size_t pusher = esc_queue_[k].second;
      const NodeId e = escape_from(m, agents, j, pusher);
      if (!e.valid()) {
        if (pusher == r && !agents[j].idle && swap == na && !cut_off(agents[j])) swap = j;
        continue;
      }
      escape_[j] = e;
      mark(taken_, e);
      stats_.escapes += !sent_[j];
      // Its way out is kept clear too: who stands on it goes on ahead.
      const auto send_on = [&](NodeId x) {
        const int32_t c = stander_[x.index()];
        if (c >= 0 && static_cast<size_t>(c) != r && static_cast<size_t>(c) != j && !queued[static_cast<size_t>(c)] &&
            standing(static_cast<size_t>(c))) {
          queued[static_cast<size_t>(c)] = 1;
          esc_queue_.push_back({static_cast<size_t>(c), j});
        }
      };
      for (NodeId x : esc_path_) {
        mark(on_way_, x);
        send_on(x);
        for (NodeId y : m.conflicts->node_conflicts[x]) send_on(y);
      }
    }
    if (swap == na || pass == 1) break;
    end_rescue();
    begin_rescue(swap);
  }
  for (size_t j = 0; j < na; ++j)
    if (escape_[j].valid()) {
      agents[j].goal = escape_[j];
      agents[j].idle = agents[j].at == escape_[j];
    }
  const auto key = [&](size_t i) {
    if (agents[i].make_way) return 0;
    if (static_cast<int32_t>(i) == rescued_) return 1;
    return escape_[i].valid() && !agents[i].idle ? 2 : 3;
  };
  std::stable_sort(order_.begin(), order_.end(), [&](size_t x, size_t y) { return key(x) < key(y); });
}

void TrafficPlanner::plan(const TrafficMap& m, const std::vector<TrafficAgent>& given, OperationGraph::NodeFilter open_node,
                          OperationGraph::EdgeFilter open_edge, const std::vector<uint8_t>* yield_node,
                          const std::vector<uint8_t>* yield_edge, const std::vector<uint8_t>* passing_node,
                          const std::vector<uint8_t>* passing_edge) {
  const auto start = std::chrono::steady_clock::now();
  struct Timed {  // on every way out of plan()
    TrafficStats& st;
    std::chrono::steady_clock::time_point t0;
    ~Timed() { st.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
  } timed{stats_, start};
  ++stats_.plans;
  // The round's agents: as given, but for the goals a rescue sets.
  round_ = given;
  std::vector<TrafficAgent>& agents = round_;
  stats_.agents += static_cast<int64_t>(agents.size());
  yield_node_ = yield_node;
  yield_edge_ = yield_edge;
  const OperationGraph& g = *m.g;
  const size_t nn = g.nodes.size(), ne = g.edges.size(), na = agents.size();
  const int W = m.window;
  // Lasting closures: fallen cargo, fire, stopped AGVs and what they touch.
  std::vector<uint8_t>& cn = next_closed_node_;
  std::vector<uint8_t>& ce = next_closed_edge_;
  cn.assign(nn, 0);
  ce.assign(ne, 0);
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
    closed_node_.swap(cn);
    closed_edge_.swap(ce);
    ++version_;
  }
  // Closed now: the lasting closures and what passes through this round.
  blocked_node_ = closed_node_;
  blocked_edge_ = closed_edge_;
  if (passing_node)
    for (size_t n = 0; n < nn; ++n) blocked_node_[n] |= (*passing_node)[n] != 0;
  if (passing_edge)
    for (size_t e = 0; e < ne; ++e) blocked_edge_[e] |= (*passing_edge)[e] != 0;
  // An edge is closed (or yielded) when one of its ends or a node near it
  // is: marked from those few nodes, not by walking every edge's neighbours.
  edge_static_.assign(ne, 0);
  for (size_t n = 0; n < nn; ++n) {
    const uint8_t bits = (blocked_node_[n] ? kClosed : 0) | (yield_node && (*yield_node)[n] ? kYield : 0);
    if (!bits) continue;
    for (auto l = g.links_begin(NodeId(n)); l != g.links_end(NodeId(n)); ++l) edge_static_[l->edge.index()] |= bits;
    for (EdgeId e : m.conflicts->node_near_edges[NodeId(n)]) edge_static_[e.index()] |= bits;
  }
  plans_.resize(na);
  for (auto& p : plans_) p.clear();
  // Who plans: every AGV not stopped for good.
  order_.clear();
  for (size_t i = 0; i < na; ++i)
    if (!agents[i].fixed) order_.push_back(i);
  const auto committed = [&](size_t i) { return agents[i].arrive > 0 || agents[i].busy > 0; };
  // Who stood last round, for want of a way, goes before the rest now.
  std::vector<uint8_t>& promoted = promoted_;
  promoted.assign(na, 0);
  if (stood_.size() == na) promoted.swap(stood_);
  stood_.assign(na, 0);
  // Where every AGV is bound to be first (the rest of its edge, its
  // handling) is reserved before anyone plans; then all plan in priority order.
  std::stable_sort(order_.begin(), order_.end(), [&](size_t x, size_t y) {
    if (agents[x].make_way != agents[y].make_way) return agents[x].make_way;
    if (promoted[x] != promoted[y]) return promoted[x] > promoted[y];
    return agents[x].rank < agents[y].rank;
  });
  agents_ = &agents;
  table_.reset(*m.conflicts, static_cast<size_t>(W) + 1);
  reserve_committed(m);
  std::vector<uint8_t>& planned = planned_;
  planned.assign(na, 0);
  // Who stands where now (not yet planned): planning for an AGV whose way
  // runs over one of them plans that one first, so it gets out of the way
  // (priority inheritance, as PIBT does).
  stander_.assign(nn, -1);
  for (size_t i : order_)
    if (agents[i].arrive == 0) stander_[agents[i].at.index()] = static_cast<int32_t>(i);
  if (!ghosts) rescue(m, agents);
  std::vector<uint8_t>& on_stack = on_stack_;
  on_stack.assign(na, 0);
  stack_.clear();
  if (ways_.size() < na + 1) ways_.resize(na + 1);
  if (keep_offs_.size() < na + 1) keep_offs_.resize(na + 1);
  size_t depth = 0;  // of the inheritance: each level has its own way and constraints
  sequence_.clear();
  // Planned for `pusher`, whose way reaches where it stands at step `needed`.
  const auto plan_one = [&](auto&& self, size_t i, size_t pusher, int needed) -> void {
    if (planned[i] || on_stack[i]) return;
    on_stack[i] = 1;
    stack_.push_back(i);
    std::vector<WayStep>& way = ways_[depth];
    way_of(m, agents[i], way, m.window);
    ++depth;
    for (const WayStep& w : way) {
      const auto inherit = [&](NodeId x) {
        const int32_t j = stander_[x.index()];
        if (j >= 0 && static_cast<size_t>(j) != i && !agents[static_cast<size_t>(j)].idle) self(self, static_cast<size_t>(j), i, w.step);
      };
      inherit(w.node);
      for (NodeId x : m.conflicts->node_conflicts[w.node]) inherit(x);
      for (NodeId x : m.conflicts->edge_near_nodes[w.edge]) inherit(x);
    }
    // Off the places of those it is planned for (its pusher, that one's
    // pusher and so on up) and of what touches them, and out of its pusher's
    // way by when it needs it (PIBT's rule), as far as it can. Off its
    // pusher's place alone, the last of a chain (A pushes B pushes C pushes
    // D) planned its way through a place touching A's; A could not leave
    // before the chain had moved, so none did, for good: the 3,200-shelf
    // hall stood 900-2,000 s in 3 of 8 episodes (docs/model.md, "Traffic").
    --depth;
    stack_.pop_back();
    std::vector<Forbid>& keep_off = keep_offs_[depth];
    keep_off.clear();
    if (pusher < na) {
      const auto keep_off_place = [&](NodeId n) {
        keep_off.push_back({n, kNoEdge, 0, W});
        for (NodeId x : m.conflicts->node_conflicts[n]) keep_off.push_back({x, kNoEdge, 0, W});
      };
      for (size_t s : stack_) {
        keep_off_place(agents[s].at);
        if (agents[s].left.valid()) keep_off.push_back({agents[s].left, kNoEdge, 0, W});
      }
      if (!committed(i)) keep_off.push_back({agents[i].at, kNoEdge, std::max(1, needed - 2), W});
    }
    if (agents[i].make_way && !committed(i)) {
      keep_off.push_back({agents[i].at, kNoEdge, kMakeWayBy, W});
      for (NodeId x : m.conflicts->node_conflicts[agents[i].at]) keep_off.push_back({x, kNoEdge, kMakeWayBy, W});
    }
    plan_alone(m, agents, i, planned, keep_off.empty() ? nullptr : &keep_off);
    planned[i] = 1;
    sequence_.push_back(i);
    on_stack[i] = 0;
  };
  if (ghosts) {
    ignore_reservations_ = true;
    for (size_t i : order_) {
      if (!search(m, i, agents[i])) plans_[i].assign(1, {agents[i].at, agents[i].edge, 0, std::min(agents[i].arrive, W), W});
      sequence_.push_back(i);
    }
    ignore_reservations_ = false;
  } else {
    for (size_t i : order_) plan_one(plan_one, i, na, 0);
  }
  for (size_t i = 0; i < na; ++i)
    if (agents[i].fixed) plans_[i].assign(1, {agents[i].at, agents[i].edge, 0, 0, W});
  // The dependency graph: per node, who visits or passes it, in plan order.
  for (const int32_t n : at_node_used_) at_node_[static_cast<size_t>(n)].clear();
  for (const int32_t e : at_edge_used_) at_edge_[static_cast<size_t>(e)].clear();
  at_node_used_.clear();
  at_edge_used_.clear();
  at_node_.resize(nn);
  at_edge_.resize(ne);
  const auto at_node = [&](NodeId n) -> auto& {
    auto& v = at_node_[n.index()];
    if (v.empty()) at_node_used_.push_back(n.value());
    return v;
  };
  for (size_t i = 0; i < na; ++i) {
    const int32_t who = static_cast<int32_t>(i);
    if (agents[i].left.valid()) at_node(agents[i].left).push_back({who, kLeftFlag | 0});
    for (size_t k = 0; k < plans_[i].size(); ++k) {
      const Visit& x = plans_[i][k];
      const int32_t visit = static_cast<int32_t>(k);
      at_node(x.node).push_back({who, visit});
      if (!x.via.valid()) continue;
      if (at_edge_[x.via.index()].empty()) at_edge_used_.push_back(x.via.value());
      at_edge_[x.via.index()].push_back({who, visit});
      for (NodeId near : m.conflicts->edge_near_nodes[x.via]) at_node(near).push_back({who, kNearFlag | visit});
    }
  }
  rank_pos_.assign(na, static_cast<int>(na));
  for (size_t k = 0; k < sequence_.size(); ++k) rank_pos_[sequence_[k]] = static_cast<int>(k);
  yield_node_ = yield_edge_ = nullptr;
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
  // Earlier visits to n, and with `drives` earlier drives near it, done.
  const auto clear = [&](NodeId n, bool drives) {
    for (const auto& [j32, code] : at_node_[n.index()]) {
      const size_t j = static_cast<size_t>(j32);
      if (j == agent) continue;
      const bool near = (code & kNearFlag) != 0, left = (code & kLeftFlag) != 0;
      if (near && !drives) continue;
      const int l = code & ~(kNearFlag | kLeftFlag);
      const Visit& w = plans_[j][static_cast<size_t>(l)];
      if (!before(j, l, w)) continue;
      // Done: past the node (arrived at its next visit), or past the edge it
      // drove near it or left it by.
      const bool done = near || left ? progress[j] >= l : progress[j] > l;
      if (!done) return false;
    }
    return true;
  };
  // The rule of the reservations (reservation_table.hpp): its node, what
  // touches it and the drives near it; the edge, the edges too close to it
  // and what stands near it.
  if (!clear(v.node, true)) return false;
  for (NodeId x : m.conflicts->node_conflicts[v.node])
    if (!clear(x, false)) return false;
  // Edges that come close to the one it drives in over: those driven first must be driven.
  const auto edge_clear = [&](EdgeId e) {
    for (const auto& [j32, l] : at_edge_[e.index()]) {
      const size_t j = static_cast<size_t>(j32);
      if (j != agent && before(j, l, plans_[j][static_cast<size_t>(l)]) && progress[j] < l) return false;
    }
    return true;
  };
  if (!v.via.valid()) return true;
  if (!edge_clear(v.via)) return false;
  for (EdgeId x : m.conflicts->edge_conflicts[v.via])
    if (!edge_clear(x)) return false;
  for (NodeId x : m.conflicts->edge_near_nodes[v.via])
    if (!clear(x, false)) return false;
  return true;
}

}  // namespace wire::engine
