#include "engine/policy/policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/policy/hungarian.hpp"
#include "engine/sim/avoidance.hpp"
#include "engine/sim/incidents.hpp"
#include "engine/sim/motion.hpp"

namespace wire::engine {

PolicyKind parse_policy(const std::string& name) {
  if (name == "idle") return PolicyKind::idle;
  if (name == "greedy") return PolicyKind::greedy;
  if (name == "assign") return PolicyKind::assign;
  throw std::invalid_argument("unknown policy '" + name + "' (idle, greedy, assign)");
}

const char* to_string(PolicyKind k) {
  switch (k) {
    case PolicyKind::idle: return "idle";
    case PolicyKind::greedy: return "greedy";
    case PolicyKind::assign: return "assign";
  }
  return "?";
}

NodeId responder_node_near(const SimContext& c, Vec2 p) { return responder_node_near(c, nullptr, p); }

NodeId responder_node_near(const SimContext& c, const SimState* st, Vec2 p) {
  NodeId best = kNoNode;
  double best_d = 1e300;
  for (size_t n = 0; n < c.L.gp.nodes.size(); ++n) {
    if (!c.L.responder_reachable[n]) continue;
    if (st && !responder_may_enter(c, *st, static_cast<NodeId>(n))) continue;
    const double d = distance(c.L.gp.nodes[n].pos, p);
    if (d < best_d) {
      best_d = d;
      best = static_cast<NodeId>(n);
    }
  }
  return best;
}

ResponderAction move_toward(const SimContext& c, const SimState& st, ResponderId rid, NodeId goal) {
  const Responder& r = st.responders[rid];
  if (goal == kNoNode) return {};
  // Round AGVs standing in the way where there is a way round (else up to
  // them: it waits there for them to move on).
  auto enter = [&](NodeId n) { return responder_may_enter(c, st, n); };
  auto ok = [&](NodeId n) { return enter(n) && (n == goal || !agv_stands_at(c, st, n)); };
  auto edge_ok = [&](EdgeId e) { return !st.edge_blocked[e]; };  // the moves action_options allows
  if (r.place.at_node()) {
    if (r.place.from == goal) return {};
    std::vector<NodeId> path = plan_route(c, r.place.from, goal, ok, edge_ok);
    if (path.size() < 2) path = plan_route(c, r.place.from, goal, enter, edge_ok);
    if (path.size() < 2) return {};
    return {ActionKind::move, path[1]};
  }
  // On an edge: carry on, or turn back if the goal lies behind or the way on
  // is shut.
  const double len = c.edge_length(r.place.edge);
  const NodeDistances d = route_distances(c, goal, ok);
  const bool shut = st.edge_blocked[r.place.edge] || !ok(r.place.to);
  const double ahead = shut ? 1e300 : (len - r.place.along) + d[r.place.to];
  const double behind = r.place.along + d[r.place.from];
  return {ActionKind::move, ahead <= behind ? r.place.to : r.place.from};
}

void HeuristicPolicy::reset() {
  target_.clear();
  last_open_.clear();
}

namespace {

// Where a responder goes for an incident, and how far that is.
NodeId goal_for(const SimContext& c, const SimState& st, const PhysicsWorld& world, const Incident& inc, Vec2 from) {
  switch (inc.type) {
    case IncidentType::device_failure: return responder_node_near(c, &st, st.agvs[inc.agv].pos);
    case IncidentType::shelf_anomaly: {
      // The nearest box still on the floor.
      Vec2 best = incident_position(c, st, inc);
      double best_d = 1e300;
      for (BodyId b : inc.cargo) {
        if (!cargo_in_the_way(c, world, b)) continue;
        const BodyState s = world.state(b);
        const double dd = distance({s.pos.x, s.pos.y}, from);
        if (dd < best_d) {
          best_d = dd;
          best = {s.pos.x, s.pos.y};
        }
      }
      return responder_node_near(c, &st, best);
    }
    case IncidentType::fire: return responder_node_near(c, &st, incident_position(c, st, inc));
  }
  return kNoNode;
}

double travel(const SimContext& c, const SimState& st, ResponderId r, NodeId goal) {
  if (goal == kNoNode) return 1e9;
  auto ok = [&](NodeId n) { return responder_may_enter(c, st, n); };
  const NodeId from = nearest_node(c, st.responders[r].place);
  const double d = route_distances(c, from, ok)[goal];
  return std::isfinite(d) ? d / c.s.responders.max_speed : 1e9;
}

}  // namespace

void HeuristicPolicy::choose_targets(const Simulation& sim, const std::vector<IncidentId>& open) {
  const SimContext& c = sim.context();
  const SimState& st = sim.state();
  const size_t nr = st.responders.size();
  target_.assign(nr, kNone);
  if (open.empty()) return;
  std::vector<std::vector<double>> t(nr, std::vector<double>(open.size()));
  for (size_t r = 0; r < nr; ++r)
    for (size_t i = 0; i < open.size(); ++i)
      t[r][i] = travel(c, st, static_cast<ResponderId>(r),
                       goal_for(c, st, sim.world(), st.incidents[open[i]], st.responders[r].pos));
  if (kind_ == PolicyKind::greedy) {
    std::vector<uint8_t> taken(open.size(), 0);
    for (size_t r = 0; r < nr; ++r) {
      int best = -1, any = -1;
      for (size_t i = 0; i < open.size(); ++i) {
        if (any < 0 || t[r][i] < t[r][any]) any = static_cast<int>(i);
        if (!taken[i] && (best < 0 || t[r][i] < t[r][best])) best = static_cast<int>(i);
      }
      const int pick = best >= 0 ? best : any;  // all handled: help the nearest
      taken[pick] = 1;
      target_[r] = open[pick];
    }
    return;
  }
  // assign: one responder per incident by least total travel time; when there
  // are more responders than incidents the rest join their nearest incident.
  const size_t rows = std::min(nr, open.size());
  std::vector<std::vector<double>> cost;
  std::vector<size_t> row_r;
  if (nr <= open.size()) {
    for (size_t r = 0; r < nr; ++r) {
      cost.push_back(t[r]);
      row_r.push_back(r);
    }
    const std::vector<int> col = hungarian(cost);
    for (size_t k = 0; k < rows; ++k) target_[row_r[k]] = open[col[k]];
  } else {
    // Incidents as rows, responders as columns.
    for (size_t i = 0; i < open.size(); ++i) {
      std::vector<double> row(nr);
      for (size_t r = 0; r < nr; ++r) row[r] = t[r][i];
      cost.push_back(row);
    }
    const std::vector<int> col = hungarian(cost);
    for (size_t i = 0; i < open.size(); ++i) target_[col[i]] = open[i];
    for (size_t r = 0; r < nr; ++r) {
      if (target_[r] != kNone) continue;
      size_t best = 0;
      for (size_t i = 1; i < open.size(); ++i)
        if (t[r][i] < t[r][best]) best = i;
      target_[r] = open[best];
    }
  }
}

ResponderAction HeuristicPolicy::pursue(const Simulation& sim, ResponderId rid, IncidentId target) const {
  const SimContext& c = sim.context();
  const SimState& st = sim.state();
  const Responder& r = st.responders[rid];
  const ActionOptions o = sim.options(rid);
  // Full, or nothing left to pick up: take the load to the drop zone.
  const bool cargo_job = target != kNone && st.incidents[target].type == IncidentType::shelf_anomaly;
  if (r.carrying > 0 && (r.carrying >= c.s.responders.carry_capacity || !cargo_job || o.pickup == kNoBody)) {
    bool more = false;
    if (cargo_job)
      for (BodyId b : st.incidents[target].cargo) more |= cargo_in_the_way(c, sim.world(), b);
    if (r.carrying >= c.s.responders.carry_capacity || !more || !cargo_job) {
      if (o.at_drop_zone) return {ActionKind::drop, kNoNode};
      return move_toward(c, st, rid, c.L.gp.station_node[c.drop_stations.front()]);
    }
  }
  if (target == kNone) return move_toward(c, st, rid, c.depot_node);
  const Incident& inc = st.incidents[target];
  if (inc.type == IncidentType::fire && r.extinguishant < 2.0) {
    // Refill first; stay at the depot until the tank is full.
    if (distance(r.pos, c.L.gp.nodes[c.depot_node].pos) <= c.k.depot_range &&
        r.extinguishant < c.s.responders.extinguishant)
      return {};
    return move_toward(c, st, rid, c.depot_node);
  }
  if ((inc.type == IncidentType::device_failure || inc.type == IncidentType::fire) && o.respond == target)
    return {ActionKind::respond, kNoNode};
  if (inc.type == IncidentType::shelf_anomaly && o.pickup != kNoBody) {
    for (BodyId b : inc.cargo)
      if (b == o.pickup) return {ActionKind::pickup, kNoNode};
  }
  const NodeId goal = goal_for(c, st, sim.world(), inc, r.pos);
  ResponderAction a = move_toward(c, st, rid, goal);
  if (a.kind == ActionKind::stay && inc.type == IncidentType::device_failure && inc.work < c.s.incidents.response_time) {
    // At the nearest node but out of reach: go along the device's edge.
    const Agv& agv = st.agvs[inc.agv];
    if (!agv.place.at_node()) {
      // The G' nodes its lane-graph edge runs between.
      const NodeId from = c.L.lanes.gp_node[agv.place.from], to = c.L.lanes.gp_node[agv.place.to];
      const NodeId other = from == r.place.from ? to : from;
      if (c.edge_between(r.place.from, other).valid()) a = {ActionKind::move, other};
    }
  }
  return a;
}

std::vector<ResponderAction> HeuristicPolicy::act(const Simulation& sim) {
  const SimState& st = sim.state();
  std::vector<ResponderAction> out(st.responders.size());
  if (kind_ == PolicyKind::idle) return out;
  std::vector<IncidentId> open;
  for (size_t i = 0; i < st.incidents.size(); ++i)
    if (active(st.incidents[i])) open.push_back(static_cast<IncidentId>(i));
  // Greedy re-chooses every decision; assign when the set of incidents changes.
  if (kind_ == PolicyKind::greedy || open != last_open_ || target_.size() != st.responders.size()) {
    choose_targets(sim, open);
    last_open_ = open;
  }
  for (size_t r = 0; r < out.size(); ++r) out[r] = pursue(sim, static_cast<ResponderId>(r), target_[r]);
  return out;
}

}  // namespace wire::engine
