#include "engine/sim/incidents.hpp"

#include <algorithm>
#include <cmath>

#include "engine/sim/cargo.hpp"
#include "engine/sim/fire.hpp"
#include "engine/sim/operations.hpp"
#include "engine/sim/trace.hpp"
#include "engine/sim/motion.hpp"

namespace wire::engine {

const char* to_string(IncidentState s) {
  switch (s) {
    case IncidentState::scheduled: return "scheduled";
    case IncidentState::no_impact: return "no_impact";
    case IncidentState::open: return "open";
    case IncidentState::resolved: return "resolved";
    case IncidentState::failed: return "failed";
  }
  return "?";
}

const char* to_string(FailCause c) {
  switch (c) {
    case FailCause::none: return "none";
    case FailCause::spread: return "spread";
    case FailCause::deadline: return "deadline";
    case FailCause::time_limit: return "time_limit";
    case FailCause::episode_end: return "episode_end";
  }
  return "?";
}

std::array<double, 3> severity(const SeverityModel& m, const std::array<double, 3>& x) {
  std::array<double, 3> u{};
  for (int k = 0; k < 3; ++k) u[k] = m.alpha[k] + m.beta[k][0] * x[0] + m.beta[k][1] * x[1] + m.beta[k][2] * x[2];
  const double top = std::max({u[0], u[1], u[2]});
  double sum = 0;
  for (double& v : u) sum += v = std::exp(v - top);
  for (double& v : u) v /= sum;
  return u;
}

namespace {

double thermal_margin(const SimContext& c, double T) {
  const double ign = c.s.fire.ignition_temperature;
  return (T - ign) / (ign - c.k.ambient);
}

double carried_mass(const SimContext& c, const SimState& st, const Agv& a) {
  if (a.task == kNone || a.carrying == 0) return 0;
  const Task& t = st.tasks[a.task];
  return a.carrying * c.s.type_of(c.s.shelves[t.shelf]).good_mass;
}

// The shelf face that opens onto its primary access node.
Vec2 shelf_front(const SimContext& c, int shelf, Vec2* normal) {
  Face face = Face::pos_y;
  double best = 1e300;
  for (const ShelfAccess& a : c.L.gp.access)
    if (a.shelf == shelf && a.node == c.L.gp.shelf_node[shelf] && a.approach < best) {
      best = a.approach;
      face = a.face;
    }
  const Scenario::FacePlace f = c.s.shelf_face(shelf, face);
  if (normal) *normal = f.normal;
  return f.centre;
}

// Mass of the incident's cargo still lying on free floor (boxes that came to
// rest on a shelf are back in storage), and those responders carry that are
// not yet delivered to a drop zone (boxes cleared only count once delivered).
double fallen_mass(const PhysicsWorld& world, const SimContext& c, const SimState& st, const Incident& inc) {
  double m = 0;
  const double unit = c.s.type_of(c.s.shelves[inc.shelf]).good_mass;
  for (BodyId b : inc.cargo)
    if (cargo_in_the_way(c, world, b)) m += unit;
  for (const Responder& r : st.responders)
    for (IncidentId from : r.carried_from)
      if (from.valid() && &st.incidents[from] == &inc) m += unit;
  return m;
}

double max_temperature(const SimContext& c, const SimState& st, const Incident& inc) {
  double T = c.k.ambient;
  if (inc.cell >= 0) {
    T = std::max(T, st.fire.cluster[inc.cell] >= 0 ? c.k.flame_temperature : double(st.fire.temperature[inc.cell]));
  }
  if (inc.shelf >= 0 && inc.type == IncidentType::fire)
    for (uint32_t i : c.shelf_cells[inc.shelf])
      T = std::max(T, st.fire.cluster[i] >= 0 ? c.k.flame_temperature : double(st.fire.temperature[i]));
  return T;
}

int id_of(const SimState& st, const Incident& inc) { return static_cast<int>(&inc - st.incidents.data()); }

void open_incident(SimState& st, Incident& inc) {
  inc.state = IncidentState::open;
  ++st.counters.incidents_open;
  st.vf_ever[inc.node] = 1;
  TraceEvent e{st.time, TraceKind::onset, id_of(st, inc)};
  e.value = 1 - inc.p[0];
  e.p = inc.p;
  record(st, e);
}

// Failure is decided when it happens, and -r_s is paid then (not at the end).
void fail(const SimContext& c, SimState& st, Incident& inc, FailCause cause) {
  inc.state = IncidentState::failed;
  inc.failed_at = st.time;
  inc.cause = cause;
  --st.counters.incidents_open;
  ++st.counters.incidents_failed;
  st.pending.succ -= c.s.reward.r_s;
  TraceEvent e{st.time, TraceKind::failed, id_of(st, inc)};
  e.cause = cause;
  record(st, e);
}

// An operation held up by the incident has missed its deadline since the
// incident began: the stopped device's own, or one whose AGV's way on runs
// through a node the incident's own fallen boxes block.
bool cost_a_deadline(const SimContext& c, const SimState& st, const PhysicsWorld& world, const Incident& inc) {
  const auto missed = [&](const Agv& a) {
    if (!a.task.valid()) return false;
    const Task& t = st.tasks[a.task];
    return t.deadline >= inc.onset && st.time >= t.deadline && t.status != TaskStatus::done && t.status != TaskStatus::late_done;
  };
  if (inc.type == IncidentType::device_failure) return missed(st.agvs[inc.agv]);
  if (inc.type != IncidentType::shelf_anomaly) return false;
  const double reach = c.cargo_reach(c.s.shelves[inc.shelf].shelf_type);
  for (const Agv& a : st.agvs) {
    if (!missed(a)) continue;
    for (NodeId n : a.route) {
      if (!st.lane_node_blocked[n]) continue;
      for (BodyId b : inc.cargo) {
        if (!cargo_in_the_way(c, world, b)) continue;
        const BodyState s = world.state(b);
        if (distance(c.L.lanes.g.nodes[n].pos, {s.pos.x, s.pos.y}) < reach) return true;
      }
    }
  }
  return false;
}

// A burning AGV's load is lost once its flames cover half of it (its
// package past half its peak): the value counts as loss where it stands, and
// its operation, with nothing left to deliver, goes to another AGV.
void burn_load(const SimContext& c, SimState& st, const Incident& inc) {
  Agv& a = st.agvs[inc.agv];
  if (a.carrying == 0 || !a.task.valid()) return;
  const auto it = std::find_if(st.fire.packages.begin(), st.fire.packages.end(), [&](const FuelPackage& p) {
    return p.shelf < 0 && p.cell == static_cast<uint32_t>(inc.cell);
  });
  if (it == st.fire.packages.end() || it->peak_share < 0.5) return;
  const double value = a.carrying * c.s.type_of(c.s.shelves[st.tasks[a.task].shelf]).good_value;
  count_loss(st, inc.node, a.carrying, value, inc.cluster, -1, id_of(st, inc));
  a.carrying = 0;
  hand_over(c, st, inc.agv);
}

// Whether an open incident has failed now, and why.
FailCause failure(const SimContext& c, const SimState& st, const PhysicsWorld& world, const Incident& inc) {
  if (inc.type == IncidentType::fire && inc.cluster >= 0) {
    // Spread beyond where it started: to any shelf from a device, to a second
    // shelf from a shelf.
    if (st.fire.clusters[inc.cluster].shelves.size() > inc.shelves_burning) return FailCause::spread;
  }
  if (cost_a_deadline(c, st, world, inc)) return FailCause::deadline;
  if (st.time - inc.onset >= c.k.incident_time_limit) return FailCause::time_limit;
  return FailCause::none;
}

}  // namespace

bool cargo_in_the_way(const SimContext& c, const PhysicsWorld& world, BodyId b) {
  if (!world.exists(b)) return false;
  const BodyState s = world.state(b);
  const Grid& g = c.L.raster.grid;
  int x, y;
  return !(g.cell_of({s.pos.x, s.pos.y}, x, y) && c.L.raster.solid(g.index(x, y)));
}

Vec2 incident_position(const SimContext& c, const SimState& st, const Incident& inc) {
  if (inc.agv.valid()) return st.agvs[inc.agv].pos;
  if (inc.type == IncidentType::fire && inc.cluster >= 0 && st.fire.clusters[inc.cluster].alive)
    return st.fire.clusters[inc.cluster].centre;
  if (inc.shelf >= 0) return shelf_front(c, inc.shelf, nullptr);
  return c.L.gp.nodes[inc.node].pos;
}

std::array<double, 3> explanatory(const SimContext& c, const SimState& st, const PhysicsWorld& world, const Incident& inc) {
  std::array<double, 3> x{0, 0, 0};
  switch (inc.type) {
    case IncidentType::device_failure: {
      const Agv& a = st.agvs[inc.agv];
      // Abnormal until repaired: X keeps the speed the device failed at.
      x[0] = inc.work >= c.s.incidents.response_time ? 0.0 : inc.onset_speed;
      x[1] = carried_mass(c, st, a) / 10;
      x[2] = thermal_margin(c, temperature_at(c, st, a.pos));
      break;
    }
    case IncidentType::shelf_anomaly:
      x[1] = fallen_mass(world, c, st, inc) / 10;
      x[2] = thermal_margin(c, temperature_at(c, st, c.s.shelves[inc.shelf].pos));
      break;
    case IncidentType::fire: {
      const double T = max_temperature(c, st, inc);
      const bool burning = T >= c.k.flame_temperature;
      if (inc.agv.valid()) {
        x[0] = burning ? inc.onset_speed : 0.0;
        x[1] = burning ? carried_mass(c, st, st.agvs[inc.agv]) / 10 : 0.0;
      }
      x[2] = thermal_margin(c, T);
      break;
    }
  }
  return x;
}

void schedule_incidents(const SimContext& c, SimState& st, Rng& rng) {
  const IncidentsDef& d = c.s.incidents;
  st.incidents.clear();
  const double sum = d.weights[0] + d.weights[1] + d.weights[2];
  if (sum <= 0) return;
  for (int i = 0; i < d.count; ++i) {
    Incident inc;
    inc.type = static_cast<IncidentType>(rng.categorical(d.weights.data(), 3));
    inc.onset = rng.uniform(d.onset[0], d.onset[1]);
    st.incidents.push_back(inc);
  }
  std::stable_sort(st.incidents.begin(), st.incidents.end(), [](const Incident& a, const Incident& b) { return a.onset < b.onset; });
  st.counters.incidents_drawn = static_cast<int>(st.incidents.size());
}

void start_due_incidents(const SimContext& c, SimState& st, PhysicsWorld& world, Rng& rng) {
  const size_t drawn = static_cast<size_t>(st.counters.incidents_drawn);
  for (size_t id = 0; id < drawn; ++id) {
    Incident& inc = st.incidents[id];
    if (inc.state != IncidentState::scheduled || inc.onset > st.time) continue;
    // The device or shelf it strikes.
    std::vector<AgvId> moving, working;
    for (size_t a = 0; a < st.agvs.size(); ++a) {
      if (st.agvs[a].failed) continue;
      working.push_back(static_cast<AgvId>(a));
      if (st.agvs[a].speed > 0.1) moving.push_back(static_cast<AgvId>(a));
    }
    const auto pick = [&](const std::vector<AgvId>& v) { return v[static_cast<size_t>(rng.uniform_int(0, static_cast<int64_t>(v.size()) - 1))]; };
    if (inc.type == IncidentType::shelf_anomaly || (inc.type == IncidentType::fire && working.empty())) {
      std::vector<int> stocked;
      for (size_t s = 0; s < st.shelf_goods.size(); ++s)
        if (st.shelf_goods[s] > 0 && !st.shelf_cargo[s].empty()) stocked.push_back(static_cast<int>(s));
      if (stocked.empty()) {
        inc.state = IncidentState::no_impact;
        ++st.counters.incidents_no_impact;
        continue;
      }
      inc.shelf = stocked[static_cast<size_t>(rng.uniform_int(0, static_cast<int64_t>(stocked.size()) - 1))];
      inc.node = c.L.gp.shelf_node[inc.shelf];
    } else {
      if (working.empty()) {
        inc.state = IncidentState::no_impact;
        ++st.counters.incidents_no_impact;
        continue;
      }
      inc.agv = moving.empty() ? pick(working) : pick(moving);
      const Agv& a = st.agvs[inc.agv];
      inc.onset_speed = a.speed;
      inc.node = agv_gp_node(c, a);
    }
    const Grid& g = c.L.raster.grid;
    if (inc.type == IncidentType::fire) {
      int x, y;
      const Vec2 at = inc.agv.valid() ? st.agvs[inc.agv].pos : c.s.shelves[inc.shelf].pos;
      g.cell_of(at, x, y);
      inc.cell = static_cast<int>(g.index(std::clamp(x, 0, g.nx - 1), std::clamp(y, 0, g.ny - 1)));
    }
    // Severity at onset, judged on what is at stake then: a device's speed and
    // load and its surroundings' heat; for a fire, the burning device's speed
    // and load in surroundings not yet heated by it; for a shelf anomaly, the
    // mass of the boxes that fall (one to half the shelf's).
    inc.x = explanatory(c, st, world, inc);
    int falling = 0;
    if (inc.type == IncidentType::fire && inc.agv.valid()) {
      inc.x[0] = inc.onset_speed;
      inc.x[1] = carried_mass(c, st, st.agvs[inc.agv]) / 10;
    }
    if (inc.type == IncidentType::shelf_anomaly) {
      const int n = static_cast<int>(st.shelf_cargo[inc.shelf].size());
      falling = static_cast<int>(rng.uniform_int(1, std::max(1, n / 2)));
      inc.x[1] = falling * c.s.type_of(c.s.shelves[inc.shelf]).good_mass / 10;
    }
    inc.p = severity(c.s.incidents.severity[static_cast<int>(inc.type)], inc.x);
    if (!has_impact(inc.p)) {
      inc.state = IncidentState::no_impact;
      ++st.counters.incidents_no_impact;
      continue;
    }
    switch (inc.type) {
      case IncidentType::device_failure: {
        Agv& a = st.agvs[inc.agv];
        a.failed = true;  // stops where it is; its reservations make it an obstacle
        ++st.blocking_version;
        a.speed = 0;
        st.replan = true;
        break;
      }
      case IncidentType::shelf_anomaly: {
        // Cargo really falls: a part of the shelf's goods is thrown off toward
        // the aisle its access point is in, and Bullet does the rest.
        auto& slots = st.shelf_cargo[inc.shelf];
        // The shelf's goods become bodies, so those thrown knock against the rest.
        materialise_shelf(c, st, world, inc.shelf);
        const int k = falling;
        Vec2 normal;
        shelf_front(c, inc.shelf, &normal);
        for (int i = 0; i < k; ++i) {
          const size_t pick_i = static_cast<size_t>(rng.uniform_int(0, static_cast<int64_t>(slots.size()) - 1));
          const BodyId b = slots[pick_i].body;
          slots.erase(slots.begin() + static_cast<long>(pick_i));
          --st.shelf_goods[inc.shelf];
          const double v = rng.uniform(1.0, 2.2);
          const Vec2 side = rotate(normal, rng.uniform(-0.5, 0.5));
          world.set_velocity(b, {side.x * v, side.y * v, rng.uniform(0.0, 0.6)},
                             {rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)});
          inc.cargo.push_back(b);
          st.floor_cargo.push_back({b, c.s.shelves[inc.shelf].shelf_type});
        }
        inc.x[1] = k * c.s.type_of(c.s.shelves[inc.shelf]).good_mass / 10;
        break;
      }
      case IncidentType::fire: {
        if (inc.agv.valid()) {
          Agv& a = st.agvs[inc.agv];
          a.failed = true;  // a burning AGV halts, for good: others take over its work
          ++st.blocking_version;
          a.speed = 0;
          st.replan = true;
          hand_over(c, st, inc.agv);
          inc.cluster = ignite(c, st, static_cast<size_t>(inc.cell), c.k.agv_fuel);
        } else {
          inc.cluster = ignite(c, st, static_cast<size_t>(inc.cell), 0);
        }
        inc.shelves_burning = st.fire.clusters[inc.cluster].shelves.size();
        break;
      }
    }
    open_incident(st, inc);
  }
}

void chain_fires(const SimContext& c, SimState& st, const PhysicsWorld& world, const std::vector<size_t>& ignited) {
  for (size_t cell : ignited) {
    const int32_t shelf = st.fire.shelf[cell];
    if (shelf < 0) continue;
    const NodeId node = c.L.gp.shelf_node[shelf];
    const bool covered = std::any_of(st.incidents.begin(), st.incidents.end(), [&](const Incident& i) {
      return active(i) && i.type == IncidentType::fire && i.shelf == shelf;
    });
    if (covered) continue;
    Incident inc;
    inc.type = IncidentType::fire;
    inc.onset = st.time;
    inc.node = node;
    inc.shelf = shelf;
    inc.chain = true;
    inc.cell = static_cast<int>(cell);
    inc.cluster = st.fire.cluster[cell];
    inc.shelves_burning = st.fire.clusters[inc.cluster].shelves.size();
    inc.x = explanatory(c, st, world, inc);
    inc.p = severity(c.s.incidents.severity[static_cast<int>(IncidentType::fire)], inc.x);
    ++st.counters.chain_fires;
    st.incidents.push_back(inc);
    open_incident(st, st.incidents.back());
  }
}

void update_incidents(const SimContext& c, SimState& st, const PhysicsWorld& world, double dt) {
  // A fire's end leaves its burnt AGV standing: a device failure to clear.
  std::vector<AgvId> burnt;
  const auto fire_over = [&](const Incident& inc) {
    if (inc.type == IncidentType::fire && inc.agv.valid() && st.agvs[inc.agv].failed) burnt.push_back(inc.agv);
  };
  for (size_t id = 0; id < st.incidents.size(); ++id) {
    Incident& inc = st.incidents[id];
    if (!active(inc)) continue;
    const int before = inc.responders_present;
    inc.responders_present = 0;
    for (const Responder& r : st.responders)
      if (r.working_on == static_cast<IncidentId>(id)) ++inc.responders_present;
    if (inc.responders_present != before) record(st, {st.time, TraceKind::responders, static_cast<int>(id), inc.responders_present});
    if (inc.responders_present > 0) inc.responded = true;
    // t_m = CT / n: n responders do n responder-seconds of work per second.
    if (inc.type == IncidentType::device_failure) inc.work += inc.responders_present * dt;
    if (inc.type == IncidentType::fire && inc.cluster >= 0 && !st.fire.clusters[inc.cluster].alive) {
      // Burning cells of the node's shelves may belong to another cluster now.
      inc.put_out = st.fire.clusters[inc.cluster].put_out;
      inc.cluster = -1;
      if (inc.shelf >= 0)
        for (uint32_t i : c.shelf_cells[inc.shelf])
          if (st.fire.cluster[i] >= 0) inc.cluster = st.fire.cluster[i];
      if (inc.cluster >= 0) inc.shelves_burning = st.fire.clusters[inc.cluster].shelves.size();
    }
    if (inc.type == IncidentType::fire && inc.agv.valid()) burn_load(c, st, inc);
    if (inc.state == IncidentState::failed && inc.type == IncidentType::fire && inc.cluster < 0) {
      inc.cleared = true;  // burnt out or put out: nothing left to fight
      record(st, {st.time, TraceKind::cleared, static_cast<int>(id)});
      fire_over(inc);
      continue;
    }
    if (inc.state == IncidentState::open) {
      const FailCause cause = failure(c, st, world, inc);
      if (cause != FailCause::none) fail(c, st, inc, cause);
    }
    if (inc.type == IncidentType::device_failure && inc.work < c.s.incidents.response_time) continue;
    inc.x = explanatory(c, st, world, inc);
    inc.p = severity(c.s.incidents.severity[static_cast<int>(inc.type)], inc.x);
    // Handled (Def. 8) when P(I) is largest again after a response; a fire
    // must have been put out (one that burns itself out has not been
    // handled). A failed incident's hazard can still be removed, for no reward.
    if (!has_impact(inc.p) && inc.responded && (inc.type != IncidentType::fire || inc.put_out)) {
      if (inc.state == IncidentState::open) {
        inc.state = IncidentState::resolved;
        inc.resolved_at = st.time;
        --st.counters.incidents_open;
        ++st.counters.incidents_resolved;
        st.pending.succ += c.s.reward.r_s;
        record(st, {st.time, TraceKind::resolved, static_cast<int>(id)});
      } else {
        inc.cleared = true;
        record(st, {st.time, TraceKind::cleared, static_cast<int>(id)});
      }
      if (inc.agv.valid() && inc.type == IncidentType::device_failure) {
        st.agvs[inc.agv].failed = false;
        ++st.blocking_version;
        st.replan = true;
      }
      fire_over(inc);
    }
  }
  for (AgvId a : burnt) {
    Incident inc;
    inc.type = IncidentType::device_failure;
    inc.onset = st.time;
    inc.agv = a;
    inc.node = agv_gp_node(c, st.agvs[a]);
    inc.chain = true;  // follows from the fire; it has impact: the AGV cannot move
    inc.x = explanatory(c, st, world, inc);
    inc.p = severity(c.s.incidents.severity[static_cast<int>(IncidentType::device_failure)], inc.x);
    st.incidents.push_back(inc);
    open_incident(st, st.incidents.back());
  }
}

void finish_incidents(const SimContext& c, SimState& st) {
  for (Incident& inc : st.incidents) {
    if (inc.state == IncidentState::scheduled) {
      inc.state = IncidentState::no_impact;  // its onset lies beyond the episode
      continue;
    }
    if (inc.state == IncidentState::open) fail(c, st, inc, FailCause::episode_end);
  }
}

}  // namespace wire::engine
