#include "engine/sim/operations.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>

#include "engine/sim/cargo.hpp"
#include "engine/sim/motion.hpp"

namespace wire::engine {

const char* to_string(TaskStatus s) {
  switch (s) {
    case TaskStatus::pending: return "pending";
    case TaskStatus::in_progress: return "in_progress";
    case TaskStatus::done: return "done";
    case TaskStatus::late_done: return "late_done";
    case TaskStatus::missed: return "missed";
  }
  return "?";
}

const char* to_string(AgvMode m) {
  switch (m) {
    case AgvMode::idle: return "idle";
    case AgvMode::to_pickup: return "to_pickup";
    case AgvMode::loading: return "loading";
    case AgvMode::to_dropoff: return "to_dropoff";
    case AgvMode::unloading: return "unloading";
    case AgvMode::parking: return "parking";
    case AgvMode::stopped: return "stopped";
  }
  return "?";
}

namespace {

double handling_time(const SimContext& c, int goods) { return c.k.handling_base + c.k.handling_per_good * goods; }

std::vector<int> stations_of(const Scenario& s, StationKind kind) {
  std::vector<int> out;
  for (size_t i = 0; i < s.stations.size(); ++i)
    if (s.stations[i].kind == kind) out.push_back(static_cast<int>(i));
  return out;
}

NodeId pickup_node(const Task& t) { return t.inbound ? t.station_node : t.node; }
NodeId dropoff_node(const Task& t) { return t.inbound ? t.node : t.station_node; }
NodeId agv_node(const Agv& a) { return a.place.at_node() ? a.place.from : a.place.to; }

// --- reservations -------------------------------------------------------------
//
// An AGV holds the node it stands on and, to move, the edge and node ahead,
// and every node and edge close enough that another AGV there could touch it;
// it lets each go once past. It looks ahead through junctions to the next
// corridor node, so it never waits on a junction. Where AGVs end up waiting on
// each other in a cycle (two meeting in a corridor), the least urgent one
// retreats to the nearest node off the other's way (resolve_deadlocks).

template <class I>
bool free_for(const IdVec<I, AgvId>& holders, I r, AgvId me) { return !holders[r].valid() || holders[r] == me; }

bool node_available(const SimContext& c, const SimState& st, NodeId n, AgvId me) {
  if (st.node_blocked[n] || !free_for(st.node_holder, n, me)) return false;
  for (NodeId m : c.node_conflicts[n])
    if (!free_for(st.node_holder, m, me)) return false;
  for (EdgeId e : c.node_near_edges[n])
    if (!free_for(st.edge_holder, e, me)) return false;
  return true;
}

bool edge_available(const SimContext& c, const SimState& st, EdgeId e, AgvId me) {
  if (st.edge_blocked[e] || !free_for(st.edge_holder, e, me)) return false;
  for (NodeId n : c.edge_near_nodes[e])
    if (!free_for(st.node_holder, n, me)) return false;
  return true;
}

struct Step {
  EdgeId edge;
  NodeId node;
};

// A way ahead is a few steps (through a junction cluster): no heap needed.
struct Way {
  std::array<Step, 12> steps;
  int n = 0;
  const Step* begin() const { return steps.data(); }
  const Step* end() const { return steps.data() + n; }
  bool empty() const { return n == 0; }
};

// The way ahead from `from` along the route from index k: the next step, and
// on through junctions (degree != 2) to the next corridor node or the goal.
Way way_ahead(const SimContext& c, const Agv& a, NodeId from, size_t k) {
  Way out;
  NodeId at = from;
  for (size_t i = k; i < a.route.size() && out.n < static_cast<int>(out.steps.size()); ++i) {
    const NodeId next = a.route[i];
    const EdgeId e = c.edge_between(at, next);
    if (!e.valid()) break;
    out.steps[out.n++] = {e, next};
    if (next == a.goal || c.L.gp.degree(next) == 2) break;
    at = next;
  }
  return out;
}

bool acquire_ahead(const SimContext& c, SimState& st, AgvId me, NodeId from, size_t k) {
  const Way way = way_ahead(c, st.agvs[me], from, k);
  if (way.empty()) return false;
  for (const Step& s : way)
    if (!edge_available(c, st, s.edge, me) || !node_available(c, st, s.node, me)) return false;
  for (const Step& s : way) {
    st.edge_holder[s.edge] = me;
    st.node_holder[s.node] = me;
  }
  return true;
}

void release_node(SimState& st, NodeId n, AgvId me) {
  if (n.valid() && st.node_holder[n] == me) st.node_holder[n] = kNone;
}

void release_edge(SimState& st, EdgeId e, AgvId me) {
  if (e.valid() && st.edge_holder[e] == me) st.edge_holder[e] = kNone;
}

// Where other AGVs stand still (waiting, handling, parked, stopped): routes go
// round them when they can.
bool stands_at(const SimState& st, NodeId n, AgvId me) {
  for (size_t i = 0; i < st.agvs.size(); ++i) {
    const Agv& o = st.agvs[i];
    if (static_cast<AgvId>(i) != me && o.place.at_node() && o.place.from == n) return true;
  }
  return false;
}

// Plans the route to `goal` round fallen cargo and stopped AGVs, and round
// AGVs standing still when that is possible.
void set_route(const SimContext& c, SimState& st, SimScratch& sc, AgvId id, NodeId goal) {
  Agv& a = st.agvs[id];
  if (a.goal != goal) a.goal_since = st.time;
  a.goal = goal;
  const NodeId from = agv_node(a);
  auto hard = [&](NodeId n) {
    if (st.node_blocked[n]) return false;
    const AgvId h = st.node_holder[n];
    return !h.valid() || h == id || !st.agvs[h].failed;
  };
  auto hard_edge = [&](EdgeId e) {
    if (st.edge_blocked[e]) return false;
    const AgvId h = st.edge_holder[e];
    return !h.valid() || h == id || !st.agvs[h].failed;
  };
  auto soft = [&](NodeId n) { return hard(n) && (n == goal || !stands_at(st, n, id)); };
  std::vector<NodeId>& path = sc.path;
  c.L.gp.shortest_path(from, goal, path, sc.search, soft, hard_edge);
  if (path.empty()) c.L.gp.shortest_path(from, goal, path, sc.search, hard, hard_edge);
  if (path.empty()) c.L.gp.shortest_path(from, goal, path, sc.search);  // wait for the way to clear
  // The route lists the nodes still to reach; on an edge it starts with its end.
  a.route.assign(path.begin() + (path.empty() || !a.place.at_node() ? 0 : 1), path.end());
  if (!a.place.at_node() && a.route.empty()) a.route.push_back(a.place.to);
}

void finish_task(const SimContext& c, SimState& st, SimScratch& sc, PhysicsWorld& world, AgvId id) {
  Agv& a = st.agvs[id];
  Task& t = st.tasks[a.task];
  if (t.inbound) put_shelf_goods(c, st, world, t.shelf, a.carrying);
  a.carrying = 0;
  t.finished = st.time;
  const bool on_time = st.time <= t.deadline;
  t.status = on_time ? TaskStatus::done : TaskStatus::late_done;
  ++st.counters.ops_done;
  if (on_time) {
    ++st.counters.ops_on_time;
    st.pending.work += c.s.reward.r_w;
  } else {
    ++st.counters.ops_late;
  }
  a.task = kNone;
  // Home: a place few routes pass (an AGV idling in an aisle blocks it).
  a.mode = AgvMode::parking;
  set_route(c, st, sc, id, a.home);
}

void arrive(const SimContext& c, SimState& st, PhysicsWorld& world, AgvId id) {
  Agv& a = st.agvs[id];
  switch (a.mode) {
    case AgvMode::to_pickup: {
      Task& t = st.tasks[a.task];
      a.mode = AgvMode::loading;
      a.carrying = t.inbound ? t.goods : take_shelf_goods(st, world, t.shelf, t.goods);
      a.dwell = handling_time(c, t.goods);
      break;
    }
    case AgvMode::to_dropoff:
      a.mode = AgvMode::unloading;
      a.dwell = handling_time(c, st.tasks[a.task].goods);
      break;
    case AgvMode::parking: a.mode = AgvMode::idle; break;
    default: break;
  }
}

void after_dwell(const SimContext& c, SimState& st, SimScratch& sc, PhysicsWorld& world, AgvId id) {
  Agv& a = st.agvs[id];
  if (a.mode == AgvMode::loading) {
    a.mode = AgvMode::to_dropoff;
    set_route(c, st, sc, id, dropoff_node(st.tasks[a.task]));
  } else if (a.mode == AgvMode::unloading) {
    finish_task(c, st, sc, world, id);
  }
}

// Lower is more urgent: the task's deadline; AGVs without a task come last.
double urgency(const SimState& st, AgvId id) {
  const Agv& a = st.agvs[id];
  return a.task == kNone ? 1e18 : st.tasks[a.task].deadline;
}

// The AGV whose reservation keeps `me` from its way ahead.
AgvId blocker_ahead(const SimContext& c, const SimState& st, AgvId me) {
  const Agv& a = st.agvs[me];
  const auto other = [&](AgvId h) { return h.valid() && h != me; };
  for (const Step& s : way_ahead(c, a, a.place.from, 0)) {
    if (other(st.edge_holder[s.edge])) return st.edge_holder[s.edge];
    if (other(st.node_holder[s.node])) return st.node_holder[s.node];
    for (NodeId n : c.edge_near_nodes[s.edge])
      if (other(st.node_holder[n])) return st.node_holder[n];
    for (NodeId n : c.node_conflicts[s.node])
      if (other(st.node_holder[n])) return st.node_holder[n];
    for (EdgeId x : c.node_near_edges[s.node])
      if (other(st.edge_holder[x])) return st.edge_holder[x];
  }
  return kNone;
}

// Sends `id` to the nearest node off `other`'s way (its node, its route and
// anything close to them), over nodes no one else holds. False when there is
// no such place.
bool retreat(const SimContext& c, SimState& st, SimScratch& sc, AgvId id, AgvId other) {
  Agv& a = st.agvs[id];
  const Agv& o = st.agvs[other];
  const OperationGraph& g = c.L.gp;
  IdVec<NodeId, uint8_t>& in_way = sc.in_way;
  in_way.assign(g.nodes.size(), 0);
  const auto mark = [&](NodeId n) {
    in_way[n] = 1;
    for (NodeId m : c.node_conflicts[n]) in_way[m] = 1;
  };
  mark(agv_node(o));
  for (NodeId n : o.route) mark(n);
  // Not onto a station or another AGV's goal: it would stand in the way there.
  for (size_t i = 0; i < g.nodes.size(); ++i)
    if (g.nodes[i].roles & kStation) in_way[i] = 1;
  for (const Agv& x : st.agvs)
    if (x.goal != kNoNode && x.task != kNone) in_way[x.goal] = 1;
  const auto held_by_other = [&](NodeId n) { return st.node_holder[n].valid() && st.node_holder[n] != id; };
  IdVec<NodeId, NodeId>& prev = sc.prev;
  IdVec<NodeId, uint8_t>& seen = sc.seen;
  std::vector<NodeId>& queue = sc.queue;
  prev.assign(g.nodes.size(), kNoNode);
  seen.assign(g.nodes.size(), 0);
  queue.assign(1, a.place.from);
  seen[a.place.from] = 1;
  for (size_t qi = 0; qi < queue.size(); ++qi) {
    const NodeId n = queue[qi];
    if (!in_way[n] && n != a.place.from) {
      a.route.clear();
      for (NodeId m = n; m != a.place.from; m = prev[m]) a.route.push_back(m);
      std::reverse(a.route.begin(), a.route.end());
      a.sidestep = true;
      return true;
    }
    for (auto l = g.links_begin(n); l != g.links_end(n); ++l) {
      if (seen[l->node] || held_by_other(l->node) || st.node_blocked[l->node] || st.edge_blocked[l->edge]) continue;
      // The first step must be free to take now, or the retreat goes nowhere.
      if (n == a.place.from && (!edge_available(c, st, l->edge, id) || !node_available(c, st, l->node, id))) continue;
      seen[l->node] = 1;
      prev[l->node] = n;
      queue.push_back(l->node);
    }
  }
  return false;
}

// Another AGV stands on `id`'s goal, or set out earlier for the same dead
// end (a station spur takes one AGV at a time, and the way in is the way out).
bool goal_claimed(const SimContext& c, const SimState& st, AgvId id) {
  const Agv& a = st.agvs[id];
  if (a.goal == kNoNode) return false;
  if (st.node_holder[a.goal].valid() && st.node_holder[a.goal] != id) return true;
  if (c.L.gp.degree(a.goal) > 1) return false;
  // Far off, drive on; the queue forms only near the spur.
  double left = 0;
  NodeId at = a.place.from;
  for (NodeId n : a.route) {
    left += c.edge_length(c.edge_between(at, n));
    at = n;
  }
  if (left > c.k.spur_queue_distance) return false;
  for (size_t i = 0; i < st.agvs.size(); ++i) {
    const Agv& o = st.agvs[i];
    if (static_cast<AgvId>(i) == id || o.failed || o.goal != a.goal || o.task == kNone || o.dwell > 0) continue;
    if (o.mode != AgvMode::to_pickup && o.mode != AgvMode::to_dropoff) continue;
    if (o.goal_since < a.goal_since || (o.goal_since == a.goal_since && static_cast<AgvId>(i) < id)) return true;
  }
  return false;
}

bool parked(const Agv& o) {
  return !o.failed && o.task == kNone && o.place.at_node() && o.route.empty() && o.dwell <= 0;
}

// Moves an idle AGV out of `requester`'s way; when idle AGVs box it in, those
// move first (it follows on a later round).
bool nudge(const SimContext& c, SimState& st, SimScratch& sc, AgvId o, AgvId requester, int depth) {
  // Home first (a place few routes pass), when the way there opens now and
  // does not run along the requester's way.
  Agv& a = st.agvs[o];
  if (a.place.from != a.home) {
    set_route(c, st, sc, o, a.home);
    const Agv& r = st.agvs[requester];
    const bool along = !a.route.empty() && std::find(r.route.begin(), r.route.end(), a.route.front()) != r.route.end();
    const EdgeId e = a.route.empty() ? kNoEdge : c.edge_between(a.place.from, a.route.front());
    if (!along && e.valid() && edge_available(c, st, e, o) && node_available(c, st, a.route.front(), o)) {
      a.mode = AgvMode::parking;
      return true;
    }
    a.route.clear();
    a.goal = a.place.from;
  }
  if (retreat(c, st, sc, o, requester)) return true;
  if (depth >= 6) return false;
  const NodeId at = st.agvs[o].place.from;
  for (auto l = c.L.gp.links_begin(at); l != c.L.gp.links_end(at); ++l) {
    const AgvId q = st.node_holder[l->node];
    if (q.valid() && q != requester && q != o && parked(st.agvs[q]) && nudge(c, st, sc, q, o, depth + 1)) return true;
  }
  return false;
}

bool waiting(const Agv& a) { return !a.failed && a.place.at_node() && !a.moving && a.dwell <= 0 && !a.route.empty(); }

// AGVs waiting on each other in a cycle: the least urgent that can, retreats.
// An idle AGV parked in someone's way moves off it.
void resolve_deadlocks(const SimContext& c, SimState& st, SimScratch& sc) {
  const size_t n = st.agvs.size();
  IdVec<AgvId, AgvId>& waits_for = sc.waits_for;
  waits_for.assign(n, kNone);
  for (size_t i = 0; i < n; ++i)
    if (waiting(st.agvs[i]) && st.agvs[i].waited >= 1.0) waits_for[i] = blocker_ahead(c, st, static_cast<AgvId>(i));
  for (size_t i = 0; i < n; ++i) {
    const AgvId b = waits_for[i];
    if (b.valid() && parked(st.agvs[b])) nudge(c, st, sc, b, static_cast<AgvId>(i), 0);
  }
  // An AGV waiting for its goal to be free, standing in another's way, steps off it.
  for (size_t i = 0; i < n; ++i) {
    const AgvId b = waits_for[i];
    if (b.valid() && st.agvs[b].waiting_claim && waiting(st.agvs[b])) retreat(c, st, sc, b, static_cast<AgvId>(i));
  }
  // An idle AGV standing on another's goal goes home (or anywhere else).
  for (size_t i = 0; i < n; ++i) {
    const Agv& a = st.agvs[i];
    if (!waiting(a) || a.goal == kNoNode) continue;
    const AgvId h = st.node_holder[a.goal];
    if (!h.valid() || h == static_cast<AgvId>(i)) continue;
    Agv& o = st.agvs[h];
    if (o.failed || o.task != kNone || !o.place.at_node() || !o.route.empty() || o.dwell > 0) continue;
    if (o.home != a.goal) {
      o.mode = AgvMode::parking;
      set_route(c, st, sc, h, o.home);
    } else {
      retreat(c, st, sc, h, static_cast<AgvId>(i));
    }
  }
  // Waiting long on anything at all: step back out of the blocker's way.
  for (size_t i = 0; i < n; ++i)
    if (waits_for[i].valid() && st.agvs[i].waited >= c.k.give_way_wait) {
      if (retreat(c, st, sc, static_cast<AgvId>(i), waits_for[i])) st.agvs[i].waited = 0;
    }
  // Jammed for long all the same: a step to a neighbour picked at random (but
  // reproducibly) breaks the symmetry that keeps a knot tied.
  for (size_t i = 0; i < n; ++i) {
    Agv& a = st.agvs[i];
    if (!waiting(a) || a.waited < c.k.jam_wait) continue;
    std::vector<std::pair<EdgeId, NodeId>> free;
    for (auto l = c.L.gp.links_begin(a.place.from); l != c.L.gp.links_end(a.place.from); ++l)
      if (edge_available(c, st, l->edge, static_cast<AgvId>(i)) && node_available(c, st, l->node, static_cast<AgvId>(i)) &&
          !(c.L.gp.nodes[l->node].roles & kStation))
        free.push_back({l->edge, l->node});
    if (free.empty()) continue;
    Rng pick(static_cast<uint64_t>(st.step) * 7919 + i);
    a.route.assign(1, free[static_cast<size_t>(pick.uniform_int(0, static_cast<int64_t>(free.size()) - 1))].second);
    a.sidestep = true;
    a.waited = 0;
  }
  IdVec<AgvId, uint8_t>& done = sc.done;
  std::vector<AgvId>& chain = sc.chain;
  IdVec<AgvId, int>& pos = sc.pos;
  done.assign(n, 0);
  for (size_t start = 0; start < n; ++start) {
    // Follow the waits-for chain; a repeat closes a cycle.
    chain.clear();
    pos.assign(n, -1);
    AgvId cur = static_cast<AgvId>(start);
    while (cur.valid() && !done[cur] && pos[cur] < 0) {
      pos[cur] = static_cast<int>(chain.size());
      chain.push_back(cur);
      cur = waits_for[cur];
    }
    for (AgvId x : chain) done[x] = 1;
    if (!cur.valid() || pos[cur] < 0) continue;
    std::vector<AgvId> cycle(chain.begin() + pos[cur], chain.end());
    std::stable_sort(cycle.begin(), cycle.end(), [&](AgvId x, AgvId y) { return urgency(st, x) > urgency(st, y); });
    bool freed = false;
    for (AgvId x : cycle)
      if ((freed = retreat(c, st, sc, x, waits_for[x]))) break;
    // Everyone in the cycle boxed in: move a neighbour that boxes one of them in.
    for (size_t k = 0; !freed && k < cycle.size(); ++k) {
      const AgvId x = cycle[k];
      const NodeId at = st.agvs[x].place.from;
      for (auto l = c.L.gp.links_begin(at); !freed && l != c.L.gp.links_end(at); ++l) {
        const AgvId y = st.node_holder[l->node];
        if (!y.valid() || y == x || y == waits_for[x] || st.agvs[y].failed || !st.agvs[y].place.at_node() ||
            st.agvs[y].dwell > 0 || st.agvs[y].moving)
          continue;
        freed = retreat(c, st, sc, y, x);
      }
    }
  }
}

void wait_at_node(const SimContext& c, SimState& st, SimScratch& sc, AgvId id, double dt) {
  Agv& a = st.agvs[id];
  a.speed = 0;
  const double before = a.waited;
  a.waited += dt;
  // Every few seconds, plan again round whoever stands still now.
  if (std::floor(a.waited / c.k.replan_wait) > std::floor(before / c.k.replan_wait) && !a.sidestep)
    set_route(c, st, sc, id, a.goal);
}

}  // namespace

void release_all(SimState& st, AgvId id) {
  for (auto& h : st.node_holder)
    if (h == id) h = kNone;
  for (auto& h : st.edge_holder)
    if (h == id) h = kNone;
}

void hand_over(const SimContext& c, SimState& st, AgvId id) {
  Agv& a = st.agvs[id];
  // It keeps what lies within touching distance of where it stands (as every
  // AGV's reservations do) and lets the rest of its way go.
  const OperationGraph& g = c.L.gp;
  for (size_t n = 0; n < g.nodes.size(); ++n)
    if (st.node_holder[n] == id && distance(g.nodes[n].pos, a.pos) >= c.agv_clearance) st.node_holder[n] = kNone;
  for (size_t e = 0; e < g.edges.size(); ++e) {
    if (st.edge_holder[e] != id) continue;
    const auto& path = g.edges[e].path;
    double d = 1e300;
    for (size_t k = 1; k < path.size(); ++k) d = std::min(d, point_segment_distance(a.pos, path[k - 1], path[k]));
    if (d >= c.agv_clearance) st.edge_holder[e] = kNone;
  }
  a.route.clear();
  if (a.place.at_node()) {
    st.node_holder[a.place.from] = id;
    a.held_from = false;
  } else {
    st.edge_holder[a.place.edge] = id;  // repaired, it drives the edge to its end and stops
    st.node_holder[a.place.to] = id;
    st.node_holder[a.place.from] = id;  // it may still stand within touching distance of it
    a.held_from = true;
    a.route.push_back(a.place.to);
  }
  a.moving = a.moving && !a.place.at_node();
  a.next_ready = false;
  if (a.task.valid() && a.carrying == 0) {
    Task& t = st.tasks[a.task];
    t.status = TaskStatus::pending;
    t.agv = kNone;
    t.started = -1;
    a.task = kNone;
    a.mode = AgvMode::idle;
  }
}

void generate_tasks(const SimContext& c, SimState& st, Rng& rng) {
  const Scenario& s = c.s;
  const OperationsDef& op = s.operations;
  st.tasks.clear();
  const std::vector<int> in = stations_of(s, StationKind::inbound), out = stations_of(s, StationKind::outbound);
  if (s.shelves.empty() || s.fleet.count == 0) return;
  for (int i = 0; i < op.count; ++i) {
    Task t;
    t.inbound = rng.uniform() < op.inbound_share;
    t.shelf = static_cast<int>(rng.uniform_int(0, static_cast<int64_t>(s.shelves.size()) - 1));
    t.node = c.L.gp.shelf_node[t.shelf];
    const std::vector<int>& pool = t.inbound ? in : out;
    t.station = pool[static_cast<size_t>(rng.uniform_int(0, static_cast<int64_t>(pool.size()) - 1))];
    t.station_node = c.L.gp.station_node[t.station];
    t.goods = static_cast<int>(rng.uniform_int(op.goods[0], op.goods[1]));
    t.release = rng.uniform(op.release[0], op.release[1]);
    // t_e: the transfer leg and an approach of the same length at full speed,
    // plus loading and unloading.
    const double leg = c.L.gp.distances_from(t.station_node)[t.node];
    t.expected = 2 * leg / s.fleet.max_speed + 2 * handling_time(c, t.goods);
    t.deadline = t.release + rng.uniform(op.deadline_slack[0], op.deadline_slack[1]) * t.expected;
    st.tasks.push_back(t);
  }
}

void place_agvs(const SimContext& c, SimState& st, PhysicsWorld& world) {
  st.agvs.assign(c.s.fleet.count, Agv{});
  for (int i = 0; i < c.s.fleet.count; ++i) {
    Agv& a = st.agvs[static_cast<size_t>(i)];
    a.home = c.parking[static_cast<size_t>(i) % c.parking.size()];
    a.place = {a.home, a.home, kNoEdge, 0};
    a.pos = c.L.gp.nodes[a.home].pos;
    a.body = world.add_kinematic_box(c.s.fleet.size, {a.pos.x, a.pos.y, 0.5 * c.s.fleet.size.z + 0.01}, 0);
    if (!st.node_holder[a.home].valid()) st.node_holder[a.home] = AgvId(i);
  }
}

void dispatch_tasks(const SimContext& c, SimState& st, SimScratch& sc) {
  std::vector<TaskId>& ready = sc.ready;
  ready.clear();
  for (size_t i = 0; i < st.tasks.size(); ++i)
    if (st.tasks[i].status == TaskStatus::pending && st.tasks[i].release <= st.time) ready.push_back(static_cast<TaskId>(i));
  if (ready.empty()) return;
  std::stable_sort(ready.begin(), ready.end(), [&](TaskId a, TaskId b) { return st.tasks[a].deadline < st.tasks[b].deadline; });
  for (TaskId t : ready) {
    std::vector<AgvId>& idle = sc.idle;
    idle.clear();
    for (size_t i = 0; i < st.agvs.size(); ++i) {
      const Agv& a = st.agvs[i];
      if (!a.failed && a.task == kNone && (a.mode == AgvMode::idle || a.mode == AgvMode::parking))
        idle.push_back(static_cast<AgvId>(i));
    }
    if (idle.empty()) return;
    NodeDistances& d = sc.dist;
    c.L.gp.distances_from(pickup_node(st.tasks[t]), d, sc.search);
    AgvId best = idle[0];
    for (AgvId a : idle)
      if (d[agv_node(st.agvs[a])] < d[agv_node(st.agvs[best])]) best = a;
    Task& task = st.tasks[t];
    task.agv = best;
    task.started = st.time;
    task.status = TaskStatus::in_progress;
    Agv& a = st.agvs[best];
    a.task = t;
    a.mode = AgvMode::to_pickup;
    // On an edge it finishes the edge it holds; the new route starts there.
    if (!a.place.at_node()) {
      for (size_t n = 0; n < st.node_holder.size(); ++n)
        if (st.node_holder[n] == best && static_cast<NodeId>(n) != a.place.to &&
            !(a.held_from && static_cast<NodeId>(n) == a.place.from))
          st.node_holder[n] = kNone;
      for (size_t e = 0; e < st.edge_holder.size(); ++e)
        if (st.edge_holder[e] == best && static_cast<EdgeId>(e) != a.place.edge) st.edge_holder[e] = kNone;
    }
    set_route(c, st, sc, best, pickup_node(task));
    a.next_ready = false;
    a.sidestep = false;
  }
}

void drive_agvs(const SimContext& c, SimState& st, SimScratch& sc, PhysicsWorld& world, double dt) {
  if (st.time >= st.next_deadlock_check) {
    resolve_deadlocks(c, st, sc);
    st.next_deadlock_check = st.time + 0.5;
  }
  const double vmax = c.s.fleet.max_speed, acc = c.k.agv_accel;
  for (size_t i = 0; i < st.agvs.size(); ++i) {
    const AgvId id = static_cast<AgvId>(i);
    Agv& a = st.agvs[i];
    if (a.failed) {
      a.speed = 0;
      continue;
    }
    if (a.dwell > 0) {
      a.dwell -= dt;
      if (a.dwell <= 0) {
        a.dwell = 0;
        after_dwell(c, st, sc, world, id);
      }
      continue;
    }
    if (a.place.at_node()) {
      if (a.route.empty()) {
        a.speed = 0;
        a.waited = 0;
        if (a.sidestep) {
          a.sidestep = false;
          if (a.mode == AgvMode::idle && a.place.from != a.home) a.mode = AgvMode::parking;  // back home later
          if (a.mode != AgvMode::idle) set_route(c, st, sc, id, a.mode == AgvMode::parking ? a.home : a.goal);
        } else if (a.mode == AgvMode::to_pickup || a.mode == AgvMode::to_dropoff || a.mode == AgvMode::parking) {
          if (agv_node(a) == a.goal) arrive(c, st, world, id);
          else set_route(c, st, sc, id, a.goal);
        }
        continue;
      }
      // Never queue up to a goal another AGV stands on or is bound for first
      // (a station at the end of a spur, above all): wait here, off its way.
      a.waiting_claim = !a.sidestep && goal_claimed(c, st, id);
      if (a.waiting_claim || !acquire_ahead(c, st, id, a.place.from, 0)) {
        wait_at_node(c, st, sc, id, dt);
        continue;
      }
      a.waited = 0;
      a.moving = true;
      a.place = {a.place.from, a.route.front(), c.edge_between(a.place.from, a.route.front()), 0};
      a.held_from = true;
    }
    // On an edge: take the way on before the end, else brake to stop there.
    const double len = c.edge_length(a.place.edge);
    if (!a.next_ready && a.moving && a.route.size() >= 2 &&
        len - a.place.along < 0.5 * a.speed * a.speed / acc + 0.5)
      a.next_ready = acquire_ahead(c, st, id, a.place.to, 1);
    const double rem = len - a.place.along;
    const double target = a.next_ready ? vmax : std::min(vmax, std::sqrt(2 * acc * std::max(rem, 0.0)));
    a.speed = std::max(approach(a.speed, target, acc, dt), std::min(0.1, vmax));  // never stall short of the node
    a.place.along += a.speed * dt;
    // The node left behind is let go once clear of it, unless the way on
    // comes back through it (a U-turn).
    const auto needed_ahead = [&](NodeId n, EdgeId e) {
      if (!a.next_ready) return false;
      for (const Step& w : way_ahead(c, a, a.place.to, 1))
        if (w.node == n || w.edge == e) return true;
      return false;
    };
    if (a.held_from && a.place.along > c.agv_clearance && !needed_ahead(a.place.from, kNoEdge)) {
      release_node(st, a.place.from, id);
      a.held_from = false;
    }
    if (a.place.along >= len) {
      const NodeId to = a.place.to;
      const double over = a.place.along - len;
      if (!needed_ahead(kNoNode, a.place.edge)) release_edge(st, a.place.edge, id);
      if (a.held_from && !needed_ahead(a.place.from, kNoEdge)) release_node(st, a.place.from, id);
      a.held_from = false;
      a.route.erase(a.route.begin());
      if (a.next_ready && !a.route.empty()) {
        a.place = {to, a.route.front(), c.edge_between(to, a.route.front()), over};
        a.held_from = true;
      } else {
        a.place = {to, to, kNoEdge, 0};
        a.speed = 0;
        a.moving = false;
      }
      a.next_ready = false;
    }
    pose_on_graph(c, a, 0.5 * c.s.fleet.size.z + 0.01, world);
  }
}

void judge_deadlines(const SimContext& c, SimState& st, bool final) {
  for (Task& t : st.tasks) {
    if (t.status == TaskStatus::done || t.status == TaskStatus::late_done) continue;
    if (!t.deadline_counted && (st.time >= t.deadline || final)) {
      // Past t_d and not done: eq. 3.2 is violated and R_work is -r_w.
      t.deadline_counted = true;
      ++st.counters.deadline_violations;
      st.pending.work -= c.s.reward.r_w;
    }
    if (final) {
      t.status = TaskStatus::missed;
      ++st.counters.ops_missed;
    }
  }
}

}  // namespace wire::engine
