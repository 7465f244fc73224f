#include "engine/sim/responders.hpp"

#include <algorithm>
#include <cmath>

#include "engine/sim/avoidance.hpp"
#include "engine/sim/fire.hpp"
#include "engine/sim/incidents.hpp"
#include "engine/sim/motion.hpp"

namespace wire::engine {
namespace {

double body_z(const SimContext& c) { return 0.5 * c.s.responders.size.z + 0.01; }

Vec2 station_pos(const SimContext& c, int i) { return c.s.stations[i].pos; }

bool near_depot(const SimContext& c, Vec2 p) {
  for (const Station& s : c.s.stations)
    if (s.kind == StationKind::depot && distance(s.pos, p) <= c.k.depot_range) return true;
  return false;
}

bool in_drop_zone(const SimContext& c, Vec2 p) {
  for (int i : c.drop_stations)
    if (distance(station_pos(c, i), p) <= c.k.depot_range) return true;
  return false;
}

// The nearest burning cell of a cluster to p, as a distance; `within` stops
// the search early (anything closer will do).
double distance_to_fire(const SimContext& c, const SimState& st, int cluster, Vec2 p, double within) {
  const FireCluster& f = st.fire.clusters[cluster];
  const Grid& g = c.L.raster.grid;
  // No cell of the cluster lies nearer than its centre less its extent.
  const double extent = g.cell * std::sqrt(2.0 * std::max(1, f.cells));
  if (distance(f.centre, p) - extent > within) return 1e300;
  double best = 1e300;
  for (uint32_t i : st.fire.burning)
    if (st.fire.cluster[i] == cluster) {
      best = std::min(best, distance(g.centre(i), p));
      if (best <= within) break;
    }
  return best;
}

// The open incident a respond at p would work on (repair or spray), if any.
IncidentId respond_target(const SimContext& c, const SimState& st, const Responder& r) {
  IncidentId best = kNone;
  double best_d = 1e300;
  for (size_t i = 0; i < st.incidents.size(); ++i) {
    const Incident& inc = st.incidents[i];
    if (!active(inc)) continue;
    double d = 1e300;
    if (inc.type == IncidentType::device_failure) {
      if (inc.work >= c.s.incidents.response_time) continue;  // repaired, waiting for conditions
      d = distance(st.agvs[inc.agv].pos, r.pos);
      if (d > c.k.respond_range) continue;
    } else if (inc.type == IncidentType::fire) {
      if (r.extinguishant <= 0 || inc.cluster < 0 || !st.fire.clusters[inc.cluster].alive) continue;
      d = distance_to_fire(c, st, inc.cluster, r.pos, c.k.spray_range);
      if (d > c.k.spray_range) continue;
    } else {
      continue;  // fallen cargo is cleared by pickup
    }
    if (d < best_d) {
      best_d = d;
      best = static_cast<IncidentId>(i);
    }
  }
  return best;
}

BodyId pickup_target(const SimContext& c, const SimState& st, const PhysicsWorld& world, const Responder& r) {
  BodyId best = kNoBody;
  double best_d = c.k.pickup_range;
  for (const auto& fc : st.floor_cargo) {
    const BodyId b = fc.body;
    if (!world.exists(b)) continue;
    const BodyState bs = world.state(b);
    const double d = distance({bs.pos.x, bs.pos.y}, r.pos);
    if (d <= best_d) {
      best_d = d;
      best = b;
    }
  }
  return best;
}

// Off a drop zone a responder puts down what it carries in a row straight
// ahead of it, kPutDownGap apart, beyond the circle its corners sweep when
// it turns on the spot (a responder turns at once onto its next edge). Side
// by side 0.4 m apart, as they were, two 0.7 m boxes overlapped, and just
// ahead of it a turn swept into them: Bullet shot them off at up to 84 m/s,
// off the floor, and 1-8 % of training episodes ended in a physics blow-up
// (docs/model.md, "Putting cargo down").
constexpr double kPutDownGap = 0.05;     // m
constexpr double kPutDownAgvRoom = 0.5;  // m a box put down keeps from every AGV

void put_down_spots(const SimContext& c, const Responder& r, std::vector<Vec2>& at) {
  at.clear();
  double ahead = c.responder_half_diagonal + kPutDownGap;
  for (int type : r.carried_types) {
    const double len = c.cargo_size[static_cast<size_t>(type)].x;
    at.push_back(r.pos + rotate({ahead + 0.5 * len, 0}, r.yaw));
    ahead += len + kPutDownGap;
  }
}

// Free floor for every box there: on the floor, off the solids, outside the
// circles the other responders sweep turning, clear of the boxes already
// down, and kPutDownAgvRoom from the AGVs (one driving by would push into a
// box put down against it).
bool room_to_put_down(const SimContext& c, const SimState& st, const PhysicsWorld& world, const Responder& r) {
  std::vector<Vec2> at;
  put_down_spots(c, r, at);
  const Vec2 fs{c.s.fleet.size.x, c.s.fleet.size.y};
  for (size_t k = 0; k < at.size(); ++k) {
    const Vec3 b3 = c.cargo_size[static_cast<size_t>(r.carried_types[k])];
    const Vec2 b{b3.x, b3.y}, p = at[k];
    const Vec2 half = rect_half_bounds(b, r.yaw) + Vec2{kPutDownGap, kPutDownGap};
    if (p.x - half.x < 0 || p.y - half.y < 0 || p.x + half.x > c.s.floor.size.x || p.y + half.y > c.s.floor.size.y) return false;
    if (c.rect_hits_solid(p, {b.x + 2 * kPutDownGap, b.y + 2 * kPutDownGap}, r.yaw, 0)) return false;
    for (const Agv& a : st.agvs)
      if (rect_distance(p, b, r.yaw, a.pos, fs, a.yaw) < kPutDownAgvRoom) return false;
    for (const Responder& o : st.responders)
      if (&o != &r && rect_distance(p, b, r.yaw, o.pos, {}, 0) < c.responder_half_diagonal + kPutDownGap) return false;
    for (const auto& f : st.floor_cargo) {
      if (!world.exists(f.body)) continue;
      const BodyState fb = world.state(f.body);
      const Vec3 f3 = c.cargo_size[static_cast<size_t>(f.type)];
      if (rect_distance(p, b, r.yaw, {fb.pos.x, fb.pos.y}, {f3.x, f3.y}, fb.yaw()) < kPutDownGap) return false;
    }
  }
  return true;
}

}  // namespace

void place_responders(const SimContext& c, SimState& st, PhysicsWorld& world) {
  st.responders.assign(c.s.responders.count, Responder{});
  for (Responder& r : st.responders) {
    r.place = {c.depot_node, c.depot_node, kNoEdge, 0};
    r.pos = c.L.gp.nodes[c.depot_node].pos;
    r.extinguishant = c.s.responders.extinguishant;
    r.body = world.add_kinematic_box(c.s.responders.size, {r.pos.x, r.pos.y, body_z(c)}, 0);
  }
}

bool responder_may_enter(const SimContext& c, const SimState& st, NodeId n) {
  if (!c.L.responder_reachable[n] || st.node_blocked[n]) return false;
  return st.fire.node_hot.empty() || !st.fire.node_hot[n];  // fire.cpp marks hot nodes each update
}

ActionOptions action_options(const SimContext& c, const SimState& st, const PhysicsWorld& world, ResponderId id) {
  ActionOptions o;
  action_options(c, st, world, id, o);
  return o;
}

void action_options(const SimContext& c, const SimState& st, const PhysicsWorld& world, ResponderId id, ActionOptions& o) {
  const Responder& r = st.responders[id];
  o.moves.clear();
  o.respond = kNone;
  o.pickup = kNoBody;
  // Fallen boxes and fire are obstacles: no move into them (turning back on
  // an edge is always possible).
  if (r.place.at_node()) {
    for (auto l = c.L.gp.links_begin(r.place.from); l != c.L.gp.links_end(r.place.from); ++l)
      if (!st.edge_blocked[l->edge] && responder_may_enter(c, st, l->node)) o.moves.push_back(l->node);
  } else {
    o.moves.push_back(r.place.from);
    if (!st.edge_blocked[r.place.edge] && responder_may_enter(c, st, r.place.to)) o.moves.push_back(r.place.to);
  }
  o.respond = respond_target(c, st, r);
  if (r.carrying < c.s.responders.carry_capacity) o.pickup = pickup_target(c, st, world, r);
  o.at_drop_zone = in_drop_zone(c, r.pos);
  o.drop = r.carrying > 0 && (o.at_drop_zone || room_to_put_down(c, st, world, r));
}

void begin_decision(const SimContext& c, SimState& st, PhysicsWorld& world, const std::vector<ResponderAction>& actions,
                    ActionOptions& o) {
  for (size_t i = 0; i < st.responders.size(); ++i) {
    Responder& r = st.responders[i];
    ResponderAction a = i < actions.size() ? actions[i] : ResponderAction{};
    action_options(c, st, world, static_cast<ResponderId>(i), o);
    switch (a.kind) {
      case ActionKind::move:
        if (std::find(o.moves.begin(), o.moves.end(), a.target) == o.moves.end()) a = {};
        break;
      case ActionKind::respond:
        if (o.respond == kNone) a = {};
        break;
      case ActionKind::pickup:
        if (r.carrying >= c.s.responders.carry_capacity) {
          ++st.counters.resource_exhaustions;  // asked to carry more than it can
          ++r.exhaustions;
          a = {};
        } else if (o.pickup == kNoBody) {
          a = {};
        } else {
          const auto it = std::find_if(st.floor_cargo.begin(), st.floor_cargo.end(),
                                       [&](const SimState::FloorCargo& f) { return f.body == o.pickup; });
          r.carried_types.push_back(it->type);
          st.floor_cargo.erase(it);
          world.remove(o.pickup);
          ++r.carrying;
          // The unit stays the incident's until it is delivered to a drop zone.
          IncidentId from = kNone;
          for (size_t k = 0; k < st.incidents.size(); ++k) {
            std::vector<BodyId>& cargo = st.incidents[k].cargo;
            const auto at = std::find(cargo.begin(), cargo.end(), o.pickup);
            if (at == cargo.end()) continue;
            cargo.erase(at);
            st.incidents[k].responded = true;
            if (!from.valid()) from = IncidentId(k);
          }
          r.carried_from.push_back(from);
        }
        break;
      case ActionKind::drop:
        if (!o.drop) {  // nothing carried, or no room here: it keeps what it carries
          a = {};
          break;
        }
        if (!o.at_drop_zone) {
          // Put down here: the boxes are back on the floor, where they may block again.
          std::vector<Vec2> spots;
          put_down_spots(c, r, spots);
          for (int k = 0; k < r.carrying; ++k) {
            const int type = r.carried_types[k];
            const Vec3 size = c.cargo_size[type];
            const Vec2 at = spots[static_cast<size_t>(k)];
            const BodyId b = world.add_dynamic_box(size, c.s.shelf_types[type].good_mass,
                                                   {at.x, at.y, 0.5 * size.z + 0.02}, r.yaw, false);
            st.floor_cargo.push_back({b, type});
            // Still the incident's fallen cargo: dropping it elsewhere clears nothing.
            if (r.carried_from[k].valid()) st.incidents[r.carried_from[k]].cargo.push_back(b);
          }
        }
        r.carrying = 0;  // at a drop zone: delivered
        r.carried_types.clear();
        r.carried_from.clear();
        break;
      case ActionKind::stay: break;
    }
    r.action = a;
  }
}

namespace {

// Takes a responder to where its place now says, keeping to the lane of
// its way where AGVs drive two, unless that would bring it into an AGV's room
// (avoidance.hpp). There it overtakes an AGV in its lane by the other lane
// when that is clear, sliding across first if it must (there and back at most
// once per edge: it would see-saw between two AGVs); else it stays where it
// was, stopped, and the fleet is asked to make way. One already too close may
// move, but not closer.
void move_clear_of_agvs(const SimContext& c, SimState& st, Responder& r, const GraphPlace& before, double dt, PhysicsWorld& world) {
  AgvId blocker;
  Vec2 p, shift;
  double yaw = r.yaw;
  const auto clear_at = [&](const GraphPlace& at, bool other_lane) {
    yaw = r.yaw;
    shift = r.shift;
    if (!at.at_node()) {
      const Vec2 want = other_lane ? c.keep_right_shift(at.edge, at.to, c.edge_length(at.edge) - at.along)
                                   : c.keep_right_shift(at.edge, at.from, at.along);
      const Vec2 d = want - shift;
      const double n = norm(d), most = c.k.responder_slide_speed * dt;
      shift = shift + (n > most ? most / n : 1.0) * d;
    }
    p = place_position(c, at, &yaw) + shift;
    if (at.at_node()) yaw = r.yaw;
    // Into no AGV's room; to one it is already too close to, no closer
    // (sliding past keeps the gap it had).
    for (size_t i = 0; i < st.agvs.size(); ++i) {
      const double gap = gap_to_agv(c, st, i, p, yaw);
      if (gap >= kBodyMargin) continue;
      if (gap < std::min(kBodyMargin, gap_to_agv(c, st, i, r.pos, r.yaw)) - 1e-9) {
        blocker = AgvId(i);
        return false;
      }
    }
    return true;
  };
  if (r.place.edge != before.edge) {
    r.overtaking = false;
    r.lane_changes = 0;
  }
  bool two_lanes = false;
  if (!r.place.at_node())
    for (const Vec2& k : c.keep_right[r.place.edge]) two_lanes |= k != Vec2{};
  // Sideways: where it was, but heading along its edge (it may only just
  // have left a node).
  const auto sideways = [&](bool other) {
    if (!two_lanes) return false;
    GraphPlace at = r.place;
    at.along = before.edge != r.place.edge ? 0.0
               : before.from == r.place.from ? before.along
                                             : c.edge_length(before.edge) - before.along;  // it has just turned back
    if (!clear_at(at, other) || distance(shift, r.shift) < 1e-9) return false;
    r.place = at;
    r.speed = 0;
    return true;
  };
  const bool keep = r.overtaking;
  const bool on = clear_at(r.place, keep);
  const AgvId ahead = blocker;  // the AGV in the way on
  if (on) {
  } else if (two_lanes && clear_at(r.place, !keep)) {
    r.overtaking = !keep;
  } else if (r.lane_changes > 0 && sideways(keep)) {  // on across, once begun
  } else if (r.lane_changes < 2 && sideways(!keep)) {
    r.overtaking = !keep;
    ++r.lane_changes;
  } else {
    r.place = before;
    r.speed = 0;
    st.counters.responder_held_seconds += dt;
    // The fleet is asked (once per AGV in its way) to make way.
    if (ahead.valid() && r.asked != ahead) st.replan = true;
    r.held_by = r.asked = ahead;
    return;
  }
  r.pos = p;
  r.yaw = yaw;
  r.shift = shift;
  world.set_kinematic_pose(r.body, {p.x, p.y, body_z(c)}, yaw);
}

}  // namespace

void drive_responders(const SimContext& c, SimState& st, PhysicsWorld& world, double dt) {
  const double vmax = c.s.responders.max_speed, acc = c.k.responder_accel;
  for (size_t i = 0; i < st.responders.size(); ++i) {
    Responder& r = st.responders[i];
    r.working_on = kNone;
    r.spraying = false;
    r.held_by = kNone;  // until it is held up again this step
    const GraphPlace before = r.place;
    if (r.action.kind == ActionKind::move) {
      const NodeId target = r.action.target;
      if (r.place.at_node()) {
        if (r.place.from != target) {
          const EdgeId e = c.edge_between(r.place.from, target);
          if (e.valid()) r.place = {r.place.from, target, e, 0};
        }
      } else if (target == r.place.from) {
        // Turn back along the same edge.
        r.place = {r.place.to, r.place.from, r.place.edge, c.edge_length(r.place.edge) - r.place.along};
      }
      if (!r.place.at_node()) {
        r.speed = approach(r.speed, vmax, acc, dt);
        r.place.along += r.speed * dt;
        if (r.place.along >= c.edge_length(r.place.edge)) r.place = {r.place.to, r.place.to, kNoEdge, 0};
      } else {
        r.speed = 0;
      }
      move_clear_of_agvs(c, st, r, before, dt, world);
    } else {
      // Any other action: brake to a stop where it is.
      r.speed = approach(r.speed, 0.0, 4 * acc, dt);
      if (!r.place.at_node() && r.speed > 0) {
        r.place.along += r.speed * dt;
        if (r.place.along >= c.edge_length(r.place.edge)) r.place = {r.place.to, r.place.to, kNoEdge, 0};
        move_clear_of_agvs(c, st, r, before, dt, world);
      }
    }
    if (r.action.kind == ActionKind::respond) {
      const IncidentId id = respond_target(c, st, r);
      if (id != kNone) {
        r.working_on = id;
        Incident& inc = st.incidents[id];
        if (inc.type == IncidentType::fire) {
          // Responder-seconds: the fire update decays by exp(-spray / tau),
          // n responders over its interval dt giving exp(-n dt / tau).
          st.fire.clusters[inc.cluster].spray_seconds += dt;
          r.extinguishant -= dt;
          r.spraying = true;
          if (r.extinguishant <= 0) {
            r.extinguishant = 0;
            ++st.counters.resource_exhaustions;
            ++r.exhaustions;
          }
        }
      }
    }
    if (!r.spraying && near_depot(c, r.pos))
      r.extinguishant = std::min(c.s.responders.extinguishant, r.extinguishant + c.k.refill_rate * dt);
  }
}

}  // namespace wire::engine
