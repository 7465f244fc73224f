#include "engine/sim/operations.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

#include "engine/sim/avoidance.hpp"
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

// Where on the lane graph an AGV picks up and drops off a task's goods.
NodeId pickup_node(const Task& t) { return t.inbound ? t.lane_station : t.lane_node; }
NodeId dropoff_node(const Task& t) { return t.inbound ? t.lane_node : t.lane_station; }
NodeId agv_node(const Agv& a) { return a.place.at_node() ? a.place.from : a.place.to; }

// --- reservations ---------------------------------------------------------------
//
// The fleet's plans (traffic.hpp) order who goes where first; reservations
// keep the bodies apart whatever the timing: an AGV holds the node it stands
// on and, to move, the edge and node ahead, and every node and edge close
// enough that another AGV there could touch it, and lets each go once past.

template <class I>
bool free_for(const IdVec<I, AgvId>& holders, I r, AgvId me) { return !holders[r].valid() || holders[r] == me; }

bool node_available(const SimContext& c, const SimState& st, NodeId n, AgvId me) {
  if (st.lane_node_blocked[n] || !free_for(st.node_holder, n, me)) return false;
  for (NodeId m : c.conflicts.node_conflicts[n])
    if (!free_for(st.node_holder, m, me)) return false;
  for (EdgeId e : c.conflicts.node_near_edges[n])
    if (!free_for(st.edge_holder, e, me)) return false;
  return true;
}

bool edge_available(const SimContext& c, const SimState& st, EdgeId e, AgvId me) {
  if (st.lane_edge_blocked[e] || !free_for(st.edge_holder, e, me)) return false;
  for (NodeId n : c.conflicts.edge_near_nodes[e])
    if (!free_for(st.node_holder, n, me)) return false;
  for (EdgeId x : c.conflicts.edge_conflicts[e])
    if (!free_for(st.edge_holder, x, me)) return false;
  return true;
}

void release_node(SimState& st, NodeId n, AgvId me) {
  if (n.valid() && st.node_holder[n] == me) st.node_holder[n] = kNone;
}

// Every reservation an AGV takes is taken here, and noted for tidy_holds.
void hold_node(SimState& st, NodeId n, AgvId id) {
  st.node_holder[n] = id;
  auto& taken = st.agvs[id].taken_nodes;
  if (std::find(taken.begin(), taken.end(), n) == taken.end()) taken.push_back(n);
}
void hold_edge(SimState& st, EdgeId e, AgvId id) {
  st.edge_holder[e] = id;
  auto& taken = st.agvs[id].taken_edges;
  if (std::find(taken.begin(), taken.end(), e) == taken.end()) taken.push_back(e);
}

// Lets go of every reservation an AGV no longer needs: it keeps the node it
// stands on (or the edge it drives and its end, and the node it left while
// still close to it) and, driving through, its next visit.
void tidy_holds(SimState& st, AgvId id) {
  Agv& a = st.agvs[id];
  if (a.failed) return;
  const Visit* next = nullptr;
  if (a.next_ready) {
    const std::vector<Visit>& plan = st.traffic.visits(id.index());
    if (static_cast<size_t>(a.visit) + 1 < plan.size()) next = &plan[static_cast<size_t>(a.visit) + 1];
  }
  const auto keep_node = [&](NodeId n) {
    return n == a.place.to || (n == a.place.from && (a.place.at_node() || a.held_from)) || (next && n == next->node);
  };
  const auto keep_edge = [&](EdgeId e) { return e == a.place.edge || (next && e == next->via); };
  for (NodeId n : a.taken_nodes)
    if (st.node_holder[n] == id && !keep_node(n)) st.node_holder[n] = kNone;
  for (EdgeId e : a.taken_edges)
    if (st.edge_holder[e] == id && !keep_edge(e)) st.edge_holder[e] = kNone;
  std::erase_if(a.taken_nodes, [&](NodeId n) { return st.node_holder[n] != id; });
  std::erase_if(a.taken_edges, [&](EdgeId e) { return st.edge_holder[e] != id; });
}

// An AGV stopping in a lane turns to face along it (it may have come in by a
// crossing): across it, it would stand out into the other lane.
double lane_heading(const SimContext& c, NodeId n, double yaw) {
  const OperationGraph& g = c.L.lanes.g;
  for (auto l = g.links_begin(n); l != g.links_end(n); ++l)
    if (c.L.lanes.one_way[l->edge.index()] && g.edges[l->edge].a == n) {
      double heading = yaw;
      c.lane_point(l->edge, n, 0, &heading);
      return heading;
    }
  return yaw;
}

// How far each AGV has come along its plan, for the dependency graph.
void fill_progress(const SimState& st, std::vector<int>& progress) {
  progress.resize(st.agvs.size());
  for (size_t i = 0; i < st.agvs.size(); ++i) progress[i] = st.agvs[i].visit - (st.agvs[i].reached ? 0 : 1);
}

// Takes the next visit of its plan when the plan's order and the
// reservations let it: holds that edge and node.
bool take_next(const SimContext& c, SimState& st, SimScratch& sc, AgvId id) {
  const Agv& a = st.agvs[id];
  const std::vector<Visit>& plan = st.traffic.visits(id.index());
  const size_t k = static_cast<size_t>(a.visit) + 1;
  if (k >= plan.size()) return false;
  const Visit& v = plan[k];
  if (!v.via.valid()) return false;
  if (st.traffic.ghosts) return true;  // AGVs pass through each other
  fill_progress(st, sc.progress);
  if (!st.traffic.may_start(c.traffic, id.index(), k, sc.progress)) return false;
  if (!edge_available(c, st, v.via, id) || !node_available(c, st, v.node, id)) return false;
  if (!lane_edge_clear_of_responders(c, st, v.via, plan[k - 1].node)) {
    st.counters.agv_held_seconds += 1.0 / c.s.episode.physics_rate;
    return false;
  }
  hold_edge(st, v.via, id);
  hold_node(st, v.node, id);
  return true;
}

// A shortest way to `goal` round fallen cargo and stopped AGVs, through
// them when there is no other (it waits for the way to clear).
void set_route(const SimContext& c, SimState& st, SimScratch& sc, AgvId id, NodeId goal) {
  Agv& a = st.agvs[id];
  if (a.goal != goal) st.replan = true;
  a.goal = goal;
  const NodeId from = agv_node(a);
  if (a.route_goal == goal && a.route_version == st.blocking_version) {
    if (a.route_from == from) return;  // found already
    // Moved on along a way round everything: the rest of a shortest way is
    // a shortest way from here (a search each round and node cost the hall
    // 40 % of its time).
    if (a.route_clear && !a.route.empty() && a.route.front() == from) {
      a.route.erase(a.route.begin());
      a.route_from = from;
      return;
    }
  }
  a.route_from = from, a.route_goal = goal, a.route_version = st.blocking_version;
  auto hard = [&](NodeId n) {
    if (st.lane_node_blocked[n]) return false;
    const AgvId h = st.node_holder[n];
    return !h.valid() || h == id || !st.agvs[h].failed;
  };
  auto hard_edge = [&](EdgeId e) {
    if (st.lane_edge_blocked[e]) return false;
    const AgvId h = st.edge_holder[e];
    return !h.valid() || h == id || !st.agvs[h].failed;
  };
  std::vector<NodeId>& path = sc.path;
  drive_path(c.L.lanes, from, goal, path, sc.search, hard, hard_edge);
  a.route_clear = !path.empty();
  if (path.empty()) drive_path(c.L.lanes, from, goal, path, sc.search);
  a.route.assign(path.begin() + (path.empty() ? 0 : 1), path.end());
}

// Where an AGV goes once its handling is over.
NodeId next_goal(const SimState& st, const Agv& a) {
  if (a.mode == AgvMode::loading) return dropoff_node(st.tasks[a.task]);
  if (a.mode == AgvMode::unloading) return a.home;
  return a.goal.valid() ? a.goal : a.home;
}

// An idle AGV parked on the way of one with work moves its parking place off
// every such way (the nearest free node that no way runs through or near),
// so when it has to give way it goes somewhere and stays there.
void clear_the_ways(const SimContext& c, SimState& st, SimScratch& sc) {
  const OperationGraph& g = c.L.lanes.g;
  IdVec<NodeId, uint8_t>& on_way = sc.on_way;
  on_way.assign(g.nodes.size(), 0);
  const auto mark = [&](NodeId n) {
    on_way[n] = 1;
    for (NodeId m : c.conflicts.node_conflicts[n]) on_way[m] = 1;
  };
  for (const Agv& a : st.agvs) {
    if (!a.task.valid() || a.failed) continue;
    NodeId at = a.place.at_node() ? a.place.from : a.place.to;
    mark(at);
    for (NodeId n : a.route) {
      mark(n);
      const EdgeId e = c.lane_between(at, n);
      if (e.valid())
        for (NodeId m : c.conflicts.edge_near_nodes[e]) on_way[m] = 1;
      at = n;
    }
  }
  for (size_t i = 0; i < st.agvs.size(); ++i) {
    Agv& a = st.agvs[i];
    if (a.failed || a.task.valid() || !a.place.at_node() || a.place.from != a.home || !on_way[a.home]) continue;
    // Breadth first over the lanes: the nearest node off every way, clear of
    // junctions and stations and of every other AGV's home.
    IdVec<NodeId, uint8_t>& seen = sc.seen;
    seen.assign(g.nodes.size(), 0);
    std::vector<NodeId>& queue = sc.queue;
    queue.assign(1, a.home);
    seen[a.home] = 1;
    NodeId found;
    for (size_t q = 0; q < queue.size() && !found.valid(); ++q) {
      for (auto l = g.links_begin(queue[q]); l != g.links_end(queue[q]); ++l) {
        const NodeId n = l->node;
        if (seen[n] || !c.L.lanes.drivable(l->edge, queue[q])) continue;
        seen[n] = 1;
        queue.push_back(n);
        if (on_way[n] || c.traffic.keep_clear(n) || (g.nodes[n].roles & kStation)) continue;
        bool taken = false;
        for (const Agv& o : st.agvs) taken |= o.home == n || o.place.from == n || o.place.to == n;
        for (NodeId m : c.conflicts.node_conflicts[n])
          for (const Agv& o : st.agvs) taken |= o.home == m;
        if (!taken) {
          found = n;
          break;
        }
      }
    }
    if (!found.valid()) continue;
    a.home = found;
    a.mode = AgvMode::parking;
    set_route(c, st, sc, static_cast<AgvId>(i), found);
  }
}

// Where the fleet's round must keep off responders (avoidance.hpp): lane
// places touching one where it is now are closed, as fallen cargo is (but
// where an AGV is now stays open to it: it may drive off); the way of one on
// the move, to the end of the edge it drives, is to be left clear (yields).
void mark_responders(const SimContext& c, const SimState& st, SimScratch& sc, const std::vector<TrafficAgent>& agents) {
  IdVec<NodeId, uint8_t>& rn = sc.responder_node;
  IdVec<EdgeId, uint8_t>& re = sc.responder_edge;
  rn.assign(c.L.lanes.g.nodes.size(), 0);
  re.assign(c.L.lanes.g.edges.size(), 0);
  sc.yield_node.assign(c.L.lanes.g.nodes.size(), 0);
  sc.yield_edge.assign(c.L.lanes.g.edges.size(), 0);
  for (const Responder& r : st.responders) {
    if (r.action.kind == ActionKind::move) {
      responder_way(c, r, sc.responder_way);
      mark_near_way(c, sc.responder_way, sc.yield_node, sc.yield_edge, sc.near_nodes, sc.near_edges);
    }
    // Within touching distance of the responder's footprint: nothing farther than both half-diagonals.
    c.lane_index.query(r.pos, r.pos, c.agv_half_diagonal + c.responder_half_diagonal + kBodyMargin, sc.near_nodes,
                       sc.near_edges);
    const uint8_t kind = r.speed > 0 || r.action.kind == ActionKind::move ? SimScratch::kResponderPasses
                                                                          : SimScratch::kResponderStands;
    for (NodeId n : sc.near_nodes)
      if (lane_node_near_responder(c, r, n)) rn[n] |= kind;
    for (EdgeId e : sc.near_edges)
      if (lane_edge_near_responder(c, r, e)) re[e] |= kind;
  }
  for (const TrafficAgent& t : agents) {
    rn[t.at] = 0;
    if (t.left.valid()) rn[t.left] = 0;
    for (auto l = c.L.lanes.g.links_begin(t.at); l != c.L.lanes.g.links_end(t.at); ++l) re[l->edge] = 0;
  }
}

constexpr int kStationQueue = 4;

// A station takes kStationQueue AGVs on their way to it at a time, first come
// first served (by when they set out for it); the others stand where they are
// and give way (planned as idle) until their turn. Unbounded, 24 of 30 AGVs in
// the 3,200-shelf hall queued along one station's ways in, the AGV on it could
// not get out, and nothing moved from t = 2,040 s of a 3,600 s episode. The
// nearest by route, as it was first, starved one AGV there for 1,380 s
// (docs/model.md, "Traffic").
void queue_for_stations(const SimContext& c, const SimState& st, std::vector<TrafficAgent>& agents) {
  const OperationGraph& g = c.L.lanes.g;
  const auto queued = [&](size_t i, NodeId s) {
    return agents[i].goal == s && st.agvs[i].dwell <= 0 && agents[i].at != s && !st.agvs[i].failed;
  };
  for (size_t i = 0; i < agents.size(); ++i) {
    const NodeId s = agents[i].goal;
    if (!s.valid() || !(g.nodes[s].roles & kStation) || !queued(i, s)) continue;
    int ahead = 0;
    for (size_t j = 0; j < agents.size(); ++j) {
      if (j == i || !queued(j, s)) continue;
      ahead += agents[j].rank < agents[i].rank || (agents[j].rank == agents[i].rank && j < i);
    }
    if (ahead >= kStationQueue) {
      agents[i].goal = agents[i].at;
      agents[i].idle = true;
    }
  }
}

// One planning round for the whole fleet, from where each AGV is now.
void plan_traffic(const SimContext& c, SimState& st, SimScratch& sc) {
  clear_the_ways(c, st, sc);
  const double step = c.traffic.step, v = c.s.fleet.max_speed;
  std::vector<TrafficAgent>& agents = sc.traffic_agents;
  agents.assign(st.agvs.size(), TrafficAgent{});
  for (size_t i = 0; i < st.agvs.size(); ++i) {
    Agv& a = st.agvs[i];
    TrafficAgent& t = agents[i];
    t.fixed = a.failed;
    if (a.place.at_node()) {
      t.at = a.place.from;
    } else {
      t.at = a.place.to;
      t.left = a.place.from;
      t.edge = a.place.edge;
      t.arrive = std::max(1, static_cast<int>(std::ceil((c.lane_length(a.place.edge) - a.place.along) / (v * step))));
    }
    t.busy = static_cast<int>(std::ceil(a.dwell / step));
    t.goal = a.dwell > 0 ? next_goal(st, a) : (a.goal.valid() ? a.goal : t.at);
    // Operations by when an AGV took them (the longest under way first), idle
    // AGVs last. By when it set out for its goal, one coming off a station
    // loaded ranked below every AGV that set out since: those coming in pushed
    // it back, and it went round an aisle to get out (docs/model.md, "Traffic").
    t.rank = a.task.valid() ? st.tasks[a.task].started : 1e12 + static_cast<double>(i);
    t.idle = !a.task.valid();
    t.stood = a.stood;
  }
  queue_for_stations(c, st, agents);
  for (const Responder& r : st.responders)
    if (r.held_by.valid()) agents[r.held_by.index()].make_way = true;
  // What each AGV driving through already holds of its old plan's next visit.
  std::vector<Visit>& held = sc.held_next;
  held.assign(st.agvs.size(), Visit{});
  for (size_t i = 0; i < st.agvs.size(); ++i) {
    const Agv& a = st.agvs[i];
    if (!a.next_ready) continue;  // (only after a first round: nothing is held before)
    const std::vector<Visit>& old = st.traffic.visits(i);
    if (static_cast<size_t>(a.visit) + 1 < old.size()) held[i] = old[static_cast<size_t>(a.visit) + 1];
  }
  mark_responders(c, st, sc, agents);
  const IdVec<NodeId, uint8_t>& rn = sc.responder_node;
  const IdVec<EdgeId, uint8_t>& re = sc.responder_edge;
  constexpr uint8_t stands = SimScratch::kResponderStands;
  st.traffic.plan(c.traffic, agents, [&](NodeId n) { return !st.lane_node_blocked[n] && !(rn[n] & stands); },
                  [&](EdgeId e) { return !st.lane_edge_blocked[e] && !(re[e] & stands); }, &sc.yield_node, &sc.yield_edge,
                  &rn, &re);
  for (size_t i = 0; i < st.agvs.size(); ++i) {
    Agv& a = st.agvs[i];
    const AgvId id = static_cast<AgvId>(i);
    const std::vector<Visit>& plan = st.traffic.visits(i);
    a.visit = 0;
    a.reached = a.place.at_node();
    // Driving through: it keeps that way when the new plan takes it too,
    // else lets it go (and stops at the end of its edge).
    if (a.next_ready && !(plan.size() > 1 && plan[1].via == held[i].via && plan[1].node == held[i].node)) a.next_ready = false;
    tidy_holds(st, id);
    if (!a.failed && a.goal.valid() && a.dwell <= 0) set_route(c, st, sc, id, a.goal);
  }
  st.replan = false;
  st.next_replan = st.time + c.k.replan_period;
}

void finish_task(const SimContext& c, SimState& st, SimScratch& sc, AgvId id) {
  Agv& a = st.agvs[id];
  Task& t = st.tasks[a.task];
  if (t.inbound) put_shelf_goods(c, st, t.shelf, a.carrying);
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

void after_dwell(const SimContext& c, SimState& st, SimScratch& sc, AgvId id) {
  Agv& a = st.agvs[id];
  if (a.mode == AgvMode::loading) {
    a.mode = AgvMode::to_dropoff;
    set_route(c, st, sc, id, dropoff_node(st.tasks[a.task]));
  } else if (a.mode == AgvMode::unloading) {
    finish_task(c, st, sc, id);
  }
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
  const OperationGraph& g = c.L.lanes.g;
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
  a.route_version = 0;
  if (a.place.at_node()) {
    hold_node(st, a.place.from, id);
    a.held_from = false;
  } else {
    hold_edge(st, a.place.edge, id);  // repaired, it drives the edge to its end and stops
    hold_node(st, a.place.to, id);
    hold_node(st, a.place.from, id);  // it may still stand within touching distance of it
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
    t.lane_node = c.L.lanes.shelf_node[t.shelf];
    t.lane_station = c.L.lanes.station_node[t.station];
    t.goods = static_cast<int>(rng.uniform_int(op.goods[0], op.goods[1]));
    t.release = rng.uniform(op.release[0], op.release[1]);
    // t_e: the transfer leg and an approach of the same length at full speed,
    // plus loading and unloading.
    const double leg = c.station_distances[static_cast<size_t>(t.station)][t.node];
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
    a.pos = c.L.lanes.g.nodes[a.home].pos;
    // Along one of its node's edges, as the traffic's rule has it (reservation_table.hpp).
    const OperationGraph& g = c.L.lanes.g;
    if (g.links_begin(a.home) != g.links_end(a.home)) c.lane_point(g.links_begin(a.home)->edge, a.home, 0, &a.yaw);
    a.yaw = lane_heading(c, a.home, a.yaw);
    a.body = world.add_kinematic_box(c.s.fleet.size, {a.pos.x, a.pos.y, 0.5 * c.s.fleet.size.z + 0.01}, a.yaw);
    if (!st.node_holder[a.home].valid()) hold_node(st, a.home, AgvId(i));
  }
}

// A station has at most kStationWork operations under way at once (on either
// leg); the others wait to be dispatched. Without it, in the 3,200-shelf hall
// the demand on two stations had 17 of 30 AGVs bound for them, those past
// their queues stood in the aisles, and the flow stopped (docs/model.md,
// "Work in progress per station").
constexpr int kStationWork = 2 * kStationQueue;

void dispatch_tasks(const SimContext& c, SimState& st, SimScratch& sc) {
  std::vector<TaskId>& ready = sc.ready;
  ready.clear();
  for (size_t i = 0; i < st.tasks.size(); ++i)
    if (st.tasks[i].status == TaskStatus::pending && st.tasks[i].release <= st.time) ready.push_back(static_cast<TaskId>(i));
  if (ready.empty()) return;
  std::stable_sort(ready.begin(), ready.end(), [&](TaskId a, TaskId b) { return st.tasks[a].deadline < st.tasks[b].deadline; });
  std::vector<int>& under_way = sc.station_work;
  under_way.assign(c.s.stations.size(), 0);
  for (const Task& x : st.tasks)
    if (x.status == TaskStatus::in_progress) ++under_way[static_cast<size_t>(x.station)];
  for (TaskId t : ready) {
    if (under_way[static_cast<size_t>(st.tasks[t].station)] >= kStationWork) continue;
    std::vector<AgvId>& idle = sc.idle;
    idle.clear();
    for (size_t i = 0; i < st.agvs.size(); ++i) {
      const Agv& a = st.agvs[i];
      if (!a.failed && a.task == kNone && (a.mode == AgvMode::idle || a.mode == AgvMode::parking))
        idle.push_back(static_cast<AgvId>(i));
    }
    if (idle.empty()) return;
    // Only as far as the nearest idle AGV (and any as near): the hall's lane
    // graph has 20,000 nodes, and the choice needs none beyond.
    IdVec<NodeId, uint8_t>& idle_at = sc.idle_at;
    idle_at.assign(c.L.lanes.g.nodes.size(), 0);
    for (AgvId a : idle) idle_at[agv_node(st.agvs[a])] = 1;
    double nearest = std::numeric_limits<double>::infinity();
    const auto settled = [&](NodeId n, double dn) {
      if (dn > nearest) return true;
      if (idle_at[n]) nearest = dn;
      return false;
    };
    NodeDistances& d = sc.dist;
    distances_to(c.L.lanes, pickup_node(st.tasks[t]), d, sc.search, settled);
    AgvId best = idle[0];
    for (AgvId a : idle)
      if (d[agv_node(st.agvs[a])] < d[agv_node(st.agvs[best])]) best = a;
    Task& task = st.tasks[t];
    task.agv = best;
    ++under_way[static_cast<size_t>(task.station)];
    task.started = st.time;
    task.status = TaskStatus::in_progress;
    Agv& a = st.agvs[best];
    a.task = t;
    a.mode = AgvMode::to_pickup;
    // On an edge it finishes the edge it holds; the new route starts there.
    a.next_ready = false;
    tidy_holds(st, best);
    set_route(c, st, sc, best, pickup_node(task));
  }
}

void drive_agvs(const SimContext& c, SimState& st, SimScratch& sc, PhysicsWorld& world, double dt) {
  if (st.replan || st.time >= st.next_replan) plan_traffic(c, st, sc);
  const double vmax = c.s.fleet.max_speed, acc = c.k.agv_accel;
  for (size_t i = 0; i < st.agvs.size(); ++i) {
    const AgvId id = static_cast<AgvId>(i);
    Agv& a = st.agvs[i];
    if (a.failed) {
      a.speed = 0;
      continue;
    }
    if (a.task.valid()) st.counters.agv_task_seconds += dt;
    if (a.dwell > 0) {
      a.dwell -= dt;
      if (a.dwell <= 0) {
        a.dwell = 0;
        after_dwell(c, st, sc, id);
      }
      continue;
    }
    if (a.place.at_node()) {
      a.speed = 0;
      if (a.place.from == a.goal && (a.mode == AgvMode::to_pickup || a.mode == AgvMode::to_dropoff || a.mode == AgvMode::parking)) {
        arrive(c, st, world, id);
        a.stood = 0;
        continue;
      }
      if (!take_next(c, st, sc, id)) {
        if (a.task.valid()) {
          st.counters.agv_wait_seconds += dt;
          a.stood += dt;
          st.counters.agv_longest_stand = std::max(st.counters.agv_longest_stand, a.stood);
        }
        continue;
      }
      const Visit& v = st.traffic.visits(i)[static_cast<size_t>(a.visit) + 1];
      a.stood = 0;
      ++a.visit;
      a.reached = false;
      a.moving = true;
      a.place = {a.place.from, v.node, v.via, 0};
      a.held_from = true;
    }
    // Stopped on its edge (repaired after a failure), it sets off again only
    // onto a way clear of responders.
    if (a.speed <= 0 && !st.traffic.ghosts && !way_on_clear_of_responders(c, st, i)) {
      st.counters.agv_held_seconds += dt;
      continue;
    }
    // On an edge: take the next visit before the end, else brake to stop there.
    const double len = c.lane_length(a.place.edge);
    if (!a.next_ready && len - a.place.along < 0.5 * a.speed * a.speed / acc + 0.5) {
      a.next_ready = take_next(c, st, sc, id);
    }
    const double rem = len - a.place.along;
    const double target = a.next_ready ? vmax : std::min(vmax, std::sqrt(2 * acc * std::max(rem, 0.0)));
    a.speed = std::max(approach(a.speed, target, acc, dt), std::min(0.1, vmax));  // never stall short of the node
    a.place.along += a.speed * dt;
    st.counters.agv_metres += a.speed * dt;
    const std::vector<Visit>& plan = st.traffic.visits(i);
    const Visit* next = a.next_ready ? &plan[static_cast<size_t>(a.visit) + 1] : nullptr;
    // The node left behind is let go once clear of it, unless the way on
    // comes back through it (a U-turn).
    if (a.held_from && a.place.along > c.agv_clearance && !(next && next->node == a.place.from)) {
      release_node(st, a.place.from, id);
      a.held_from = false;
    }
    if (a.place.along >= len) {
      const NodeId to = a.place.to;
      const double over = a.place.along - len;
      a.held_from = false;
      a.reached = true;
      if (!a.route.empty() && a.route.front() == to) {
        a.route.erase(a.route.begin());
        if (a.route_clear) a.route_from = to;  // still a shortest way, from here
        else a.route_version = 0;               // through what blocks it: search again
      }
      if (next && !(to == a.goal && a.mode != AgvMode::idle)) {
        a.place = {to, next->node, next->via, over};
        ++a.visit;
        a.reached = false;
        a.held_from = true;
      } else {  // stops here (at its goal after all, it gives back what it took on past it)
        a.place = {to, to, kNoEdge, 0};
        a.speed = 0;
        a.moving = false;
        const double turned = lane_heading(c, to, a.yaw);
        if (footprint_clear_of_responders(c, st, c.L.lanes.g.nodes[to].pos, turned)) a.yaw = turned;
      }
      a.next_ready = false;
      tidy_holds(st, id);  // lets go of the edge behind, the node left and what it no longer drives to
    }
    double heading = a.yaw;
    a.pos = lane_position(c, a.place, &heading);
    if (!a.place.at_node()) a.yaw = heading;
    world.set_kinematic_pose(a.body, {a.pos.x, a.pos.y, 0.5 * c.s.fleet.size.z + 0.01}, a.yaw);
  }
}

void judge_deadlines(const SimContext& c, SimState& st, bool final) {
  for (Task& t : st.tasks) {
    if (t.status == TaskStatus::done || t.status == TaskStatus::late_done) continue;
    if (!t.deadline_counted && (st.time >= t.deadline || final)) {
      // Past t_d and not done: eq. 3.2 is violated and R_work is -r_w. At
      // the end, undone work counts so too, due or not (ops_open says how
      // much of it was not yet due).
      t.deadline_counted = true;
      ++st.counters.deadline_violations;
      st.pending.work -= c.s.reward.r_w;
    }
    if (final) {
      t.status = TaskStatus::missed;
      ++st.counters.ops_missed;
      if (st.time < t.deadline) ++st.counters.ops_open;
    }
  }
}

}  // namespace wire::engine
