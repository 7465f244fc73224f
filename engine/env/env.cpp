#include "engine/env/env.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "engine/policy/policy.hpp"
#include "engine/sim/fire.hpp"
#include "engine/sim/incidents.hpp"
#include "engine/sim/motion.hpp"

namespace wire::engine {

const char* channel_name(int ch) {
  static const char* names[kGridChannels] = {"solid",       "agv_moving",  "agv_stopped", "responder", "cargo",
                                             "fire",        "incident_a",  "incident_b",  "incident_c", "node"};
  return ch >= 0 && ch < kGridChannels ? names[ch] : "?";
}

const char* cost_name(int k) {
  static const char* names[kCostKinds] = {"safe_distance", "time", "resource"};
  return k >= 0 && k < kCostKinds ? names[k] : "?";
}

namespace {

constexpr int kAgentFeatures = 9;      // position 2, velocity 2, extinguishant, cargo, node position 2, at node
constexpr int kIncidentFeatures = 10;  // present, type 3, distance, direction 2, severity, responders, age
constexpr int kMoveFeatures = 8;       // per move slot: direction 2, path length, incident there, blocked, occupied,
                                       // progress toward a drop station and the depot, then toward each listed
                                       // incident (max_incidents more)
constexpr size_t kMaxFields = 64;      // distance fields a workspace keeps before starting over
constexpr double kOccupiedWithin = 1.0;  // m: a body this close to a slot's node occupies it
constexpr int kEpisodeFeatures = 6;

}  // namespace

ActionLayout::ActionLayout(int max_moves) {
  stay = 0;
  move0 = 1;
  moves = max_moves;
  respond = move0 + moves;
  pickup = respond + 1;
  drop = pickup + 1;
  count = drop + 1;
}

bool ActionLayout::allowed(int k, const ActionOptions& o) const {
  if (k == stay) return true;
  if (k >= move0 && k < move0 + moves) return k - move0 < static_cast<int>(o.moves.size());
  if (k == respond) return o.respond != kNone;
  if (k == pickup) return o.pickup != kNoBody;
  if (k == drop) return o.drop;
  return false;
}

ResponderAction ActionLayout::decode(int k, const ActionOptions& o) const {
  if (!allowed(k, o)) return {};
  if (k >= move0 && k < move0 + moves) return {ActionKind::move, o.moves[k - move0]};
  if (k == respond) return {ActionKind::respond, kNoNode};
  if (k == pickup) return {ActionKind::pickup, kNoNode};
  if (k == drop) return {ActionKind::drop, kNoNode};
  return {};
}

int32_t ActionLayout::encode(const ResponderAction& a, const ActionOptions& o) const {
  int32_t k = stay;
  switch (a.kind) {
    case ActionKind::move:
      for (int m = 0; m < moves && m < static_cast<int>(o.moves.size()); ++m)
        if (o.moves[m] == a.target) k = move0 + m;
      break;
    case ActionKind::respond: k = respond; break;
    case ActionKind::pickup: k = pickup; break;
    case ActionKind::drop: k = drop; break;
    case ActionKind::stay: break;
  }
  return allowed(k, o) ? k : stay;
}

void ActionLayout::mask(const ActionOptions& o, uint8_t* out) const {
  for (int k = 0; k < count; ++k) out[k] = allowed(k, o) ? 1 : 0;
}

namespace {

template <class T>
void check_span(std::span<T> s, size_t expected, const char* call, const char* name, const char* shape) {
  check_size(s.size(), expected, call, name, shape);
}

const EnvConfig& checked(const EnvConfig& c) {
  check_env_config(c);
  return c;
}

}  // namespace

void random_allowed_actions(Rng& rng, std::span<const uint8_t> masks, int n_actions, std::span<int32_t> out) {
  for (size_t i = 0; i < out.size(); ++i) {
    int32_t pick = 0, seen = 0;
    for (int k = 0; k < n_actions; ++k)
      if (masks[i * n_actions + k] && rng.uniform_int(0, seen++) == 0) pick = k;
    out[i] = pick;
  }
}

void check_size(size_t got, size_t expected, const char* call, const char* name, const char* shape) {
  if (got != expected)
    throw ShapeError(std::string(call) + ": " + name + " has " + std::to_string(got) + " elements, expected " +
                     std::to_string(expected) + " (" + shape + ")");
}

Env::Env(ModelPtr model) : Env(model, model->scenario.env) {}

Env::Env(ModelPtr model, const EnvConfig& cfg)
    : model_(std::move(model)),
      s_(model_->scenario),
      L_(model_->layout),
      cfg_(checked(cfg)),
      sim_(model_),
      act_(cfg_.max_moves) {
  const int na = s_.responders.count;
  shapes_.agents = na;
  shapes_.actions = act_.count;
  shapes_.grid = cfg_.grid;
  shapes_.grid_size = static_cast<size_t>(cfg_.grid) * cfg_.grid * kGridChannels;
  const MoveSlotLayout slots = move_slots();  // the move slots come last but for the mask
  shapes_.vector_size = slots.offset + static_cast<size_t>(slots.features) * slots.slots + act_.count;
  shapes_.state_size = shapes_.vector_size * na + kEpisodeFeatures;
  shapes_.nodes = L_.gp.nodes.size();
  actions_.resize(na);
  options_.resize(na);
  exhaust_before_.resize(na);
  tank_before_.resize(na);
  relaxed_.resize(na);
  violations_.assign(na, {0, 0, 0});
  for (int d : sim_.context().drop_stations) drop_nodes_.push_back(L_.gp.station_node[d]);
}

void Env::check(const ObsBuffers& obs, const char* what) const {
  const size_t na = n_agents();
  check_span(obs.grid, na * grid_size(), what, "grid", "agents x channels x n x n");
  check_span(obs.vector, na * vector_size(), what, "vector", "agents x vector_size");
  check_span(obs.mask, na * n_actions(), what, "mask", "agents x actions");
}

void Env::check(const StepBuffers& out, const char* what) const {
  const size_t na = n_agents();
  check_span(out.reward, na, what, "reward", "agents");
  check_span(out.cost, na * kCostKinds, what, "cost", "agents x cost kinds");
}

void Env::reset(uint64_t seed, const ObsBuffers& obs) {
  check(obs, "Env::reset");
  sim_.reset(seed);
  violations_.assign(n_agents(), {0, 0, 0});
  unsafe_decisions_ = 0;
  observe(obs);
}

StepInfo Env::step(std::span<const int32_t> a, const ObsBuffers& obs, const StepBuffers& out) {
  return step(a, obs, out, nullptr);
}

StepInfo Env::step(std::span<const int32_t> a, const ObsBuffers& obs, const StepBuffers& out,
                   FnRef<void()> each_physics_step) {
  check_span(a, n_agents(), "Env::step", "actions", "agents");
  check(obs, "Env::step");
  check(out, "Env::step");
  const int na = n_agents();
  for (int i = 0; i < na; ++i)
    if (a[i] < 0 || a[i] >= act_.count)
      throw ShapeError("Env::step: action " + std::to_string(a[i]) + " of agent " + std::to_string(i) +
                       " is out of range 0.." + std::to_string(act_.count - 1));
  for (int i = 0; i < na; ++i) {
    actions_[i] = act_.decode(a[i], options_[i]);  // not allowed now: stay (the simulation checks again)
    exhaust_before_[i] = sim_.state().responders[i].exhaustions;
    tank_before_[i] = sim_.state().responders[i].extinguishant;
  }
  StepInfo info;
  info.team_reward = sim_.step(actions_, each_physics_step);
  for (int i = 0; i < na; ++i) out.reward[i] = static_cast<float>(info.team_reward);
  float* costs = out.cost.data();
  compute_costs(costs);
  // Resource: extinguishant sprayed (as a share of a full tank) and exhaustions.
  for (int i = 0; i < na; ++i) {
    const Responder& r = sim_.state().responders[i];
    const double used = std::max(0.0, tank_before_[i] - r.extinguishant);
    costs[i * kCostKinds + kCostResource] =
        static_cast<float>(used / s_.responders.extinguishant + (r.exhaustions - exhaust_before_[i]));
    for (int k = 0; k < kCostKinds; ++k)
      if (costs[i * kCostKinds + k] > 0) ++violations_[i][k];
  }
  for (int i = 0; i < na; ++i)
    if (costs[i * kCostKinds + kCostSafeDistance] > 0) {
      ++unsafe_decisions_;
      break;
    }
  info.time = sim_.state().time;
  info.blew_up = sim_.state().blew_up;
  info.truncated = sim_.done();  // the time limit, or a blow-up; no state ends an episode early
  info.terminated = false;
  info.incidents_open = sim_.state().counters.incidents_open;
  observe(obs);
  return info;
}

StepInfo Env::step_relaxed(std::span<const float> probs, const ObsBuffers& obs, const StepBuffers& out) {
  return step_relaxed(probs, obs, out, nullptr);
}

StepInfo Env::step_relaxed(std::span<const float> probs, const ObsBuffers& obs, const StepBuffers& out,
                           FnRef<void()> each_physics_step) {
  check_span(probs, static_cast<size_t>(n_agents()) * n_actions(), "Env::step_relaxed", "probs", "agents x actions");
  // The masks of the current observation are those options_ hold.
  for (int i = 0; i < n_agents(); ++i) {
    float best = -1e30f;
    relaxed_[i] = act_.stay;
    for (int k = 0; k < act_.count; ++k) {
      const float p = probs[static_cast<size_t>(i) * act_.count + k];
      if (act_.allowed(k, options_[i]) && p > best) {
        best = p;
        relaxed_[i] = k;
      }
    }
  }
  return step(relaxed_, obs, out, each_physics_step);
}

void Env::observe(const ObsBuffers& obs) {
  for (int i = 0; i < n_agents(); ++i) {
    action_options(sim_.context(), sim_.state(), sim_.world(), ResponderId(i), options_[i]);
    observe_agent(i, obs.grid.data() + static_cast<size_t>(i) * grid_size(),
                  obs.vector.data() + static_cast<size_t>(i) * vector_size(),
                  obs.mask.data() + static_cast<size_t>(i) * act_.count, ws_);
  }
}

void Env::stamp(float* grid, Vec2 centre, Vec2 p, double radius, int ch, float value) const {
  const int n = cfg_.grid;
  const double half = 0.5 * (n - 1);
  const double gx = (p.x - centre.x) / cfg_.cell + half, gy = (p.y - centre.y) / cfg_.cell + half;
  const int r = static_cast<int>(std::ceil(radius / cfg_.cell));
  const int x0 = static_cast<int>(std::lround(gx)), y0 = static_cast<int>(std::lround(gy));
  for (int y = y0 - r; y <= y0 + r; ++y)
    for (int x = x0 - r; x <= x0 + r; ++x) {
      if (x < 0 || y < 0 || x >= n || y >= n) continue;
      if (std::hypot((x - gx) * cfg_.cell, (y - gy) * cfg_.cell) > radius + 0.5 * cfg_.cell) continue;
      float& v = grid[(static_cast<size_t>(ch) * n + y) * n + x];
      v = std::max(v, value);
    }
}

void Env::observe_grid(int i, float* grid) const {
  const SimContext& c = sim_.context();
  const SimState& st = sim_.state();
  const Responder& me = st.responders[i];
  const int n = cfg_.grid;
  const double half = 0.5 * (n - 1);
  std::fill(grid, grid + grid_size(), 0.0f);
  const Grid& g = L_.raster.grid;
  const double ign = s_.fire.ignition_temperature, amb = c.k.ambient;
  // Cell by cell: solids and fire.
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const Vec2 p = me.pos + Vec2{(x - half) * cfg_.cell, (y - half) * cfg_.cell};
      int rx, ry;
      const size_t at = (static_cast<size_t>(y) * n + x);
      if (!g.cell_of(p, rx, ry)) {
        grid[kChSolid * n * n + at] = 1;
        continue;
      }
      const size_t ri = g.index(rx, ry);
      if (L_.raster.solid(ri)) grid[kChSolid * n * n + at] = 1;
      if (st.fire.cluster[ri] >= 0) {
        grid[kChFire * n * n + at] = 1;
      } else if (st.fire.warm || st.fire.total_hrr > 0) {
        const double T = temperature_at(c, st, p);
        grid[kChFire * n * n + at] = static_cast<float>(std::clamp((T - amb) / (ign - amb), 0.0, 1.0));
      }
    }
  const double reach = cfg_.cell * (half + 1) * M_SQRT2;
  const double agv_r = 0.5 * std::hypot(s_.fleet.size.x, s_.fleet.size.y);
  for (const Agv& a : st.agvs)
    if (distance(a.pos, me.pos) < reach + agv_r) stamp(grid, me.pos, a.pos, agv_r, a.failed ? kChAgvStopped : kChAgvMoving, 1);
  const double resp_r = 0.5 * std::hypot(s_.responders.size.x, s_.responders.size.y);
  for (int j = 0; j < n_agents(); ++j)
    if (j != i && distance(st.responders[j].pos, me.pos) < reach + resp_r)
      stamp(grid, me.pos, st.responders[j].pos, resp_r, kChResponder, 1);
  for (const auto& fc : st.floor_cargo) {
    if (!cargo_in_the_way(c, sim_.world(), fc.body)) continue;
    const BodyState b = sim_.world().state(fc.body);
    const Vec2 p{b.pos.x, b.pos.y};
    if (distance(p, me.pos) < reach) stamp(grid, me.pos, p, 0.0, kChCargo, 1);
  }
  for (const Incident& inc : st.incidents) {
    if (!active(inc)) continue;
    const Vec2 p = incident_position(c, st, inc);
    if (distance(p, me.pos) < reach) stamp(grid, me.pos, p, 0.5 * cfg_.cell, kChIncidentA + static_cast<int>(inc.type), 1);
  }
  for (size_t k = 0; k < L_.gp.nodes.size(); ++k) {
    const Vec2 p = L_.gp.nodes[k].pos;
    if (L_.responder_reachable[k] && std::abs(p.x - me.pos.x) < reach && std::abs(p.y - me.pos.y) < reach)
      stamp(grid, me.pos, p, 0.0, kChNode, 1);
  }
}

// Path lengths to node n over the G' responders can reach, from ws's cache:
// they depend on the graph alone, so a field is computed once per workspace.
const NodeDistances& Env::distances_to(NodeId n, EnvWorkspace& ws) const {
  if (ws.fields_of != &L_.gp || ws.fields.size() >= kMaxFields) {
    ws.fields.clear();
    ws.fields_of = &L_.gp;
  }
  for (const auto& [at, field] : ws.fields)
    if (at == n) return field;
  ws.fields.emplace_back(n, NodeDistances{});
  L_.gp.distances_from(n, ws.fields.back().second, ws.search,
                       [&](NodeId x) { return L_.responder_reachable[x] != 0; });
  return ws.fields.back().second;
}

// The vector part, and the mask (in the vector part and in `mask`); a null
// grid or mask is skipped.
void Env::observe_agent(int i, float* grid, float* v, uint8_t* mask, EnvWorkspace& ws) const {
  if (grid) observe_grid(i, grid);
  const SimContext& c = sim_.context();
  const SimState& st = sim_.state();
  const Responder& me = st.responders[i];
  const Vec2 fs = s_.floor.size;
  const NodeId node = nearest_node(c, me.place);
  v[0] = static_cast<float>(me.pos.x / fs.x);
  v[1] = static_cast<float>(me.pos.y / fs.y);
  v[2] = static_cast<float>(me.speed * std::cos(me.yaw) / s_.responders.max_speed);
  v[3] = static_cast<float>(me.speed * std::sin(me.yaw) / s_.responders.max_speed);
  v[4] = static_cast<float>(me.extinguishant / s_.responders.extinguishant);
  v[5] = static_cast<float>(static_cast<double>(me.carrying) / s_.responders.carry_capacity);
  v[6] = static_cast<float>(L_.gp.nodes[node].pos.x / fs.x);
  v[7] = static_cast<float>(L_.gp.nodes[node].pos.y / fs.y);
  v[8] = me.place.at_node() ? 1.0f : 0.0f;
  // Incidents to respond to (open, or failed with their hazard left), nearest by path first.
  const auto reachable = [&](NodeId x) { return L_.responder_reachable[x] != 0; };
  NodeDistances& node_dist = ws.node_dist;
  std::vector<int32_t>& order = ws.incident_order;
  L_.gp.distances_from(node, node_dist, ws.search, reachable);
  order.clear();
  for (size_t k = 0; k < st.incidents.size(); ++k)
    if (active(st.incidents[k])) order.push_back(static_cast<int32_t>(k));
  std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    return node_dist[st.incidents[a].node] < node_dist[st.incidents[b].node];
  });
  float* iv = v + kAgentFeatures;
  std::fill(iv, iv + static_cast<size_t>(kIncidentFeatures) * cfg_.max_incidents, 0.0f);
  for (int k = 0; k < cfg_.max_incidents && k < static_cast<int>(order.size()); ++k) {
    const Incident& inc = st.incidents[order[k]];
    float* f = iv + static_cast<size_t>(k) * kIncidentFeatures;
    const Vec2 p = incident_position(c, st, inc);
    const Vec2 d = p - me.pos;
    const double len = norm(d);
    const double dist = node_dist[inc.node];
    f[0] = inc.state == IncidentState::open ? 1.0f : 0.5f;  // 0.5: failed, its hazard still there
    f[1 + static_cast<int>(inc.type)] = 1;
    f[4] = static_cast<float>(std::isfinite(dist) ? dist / (fs.x + fs.y) : 2.0);
    f[5] = static_cast<float>(len > 0 ? d.x / len : 0.0);
    f[6] = static_cast<float>(len > 0 ? d.y / len : 0.0);
    f[7] = static_cast<float>(1.0 - inc.p[0]);
    f[8] = static_cast<float>(static_cast<double>(inc.responders_present) / n_agents());
    f[9] = static_cast<float>((st.time - inc.onset) / s_.episode.duration);
  }
  // Where each move slot leads (the slots' order differs from node to node,
  // so an agent must see it): the unit direction to the slot's node, the
  // path length to it, what is there, and the progress the move makes toward
  // where a responder's work is: the nearest drop station (fallen cargo goes
  // there), the depot (extinguishant), and for each listed incident the
  // reachable node nearest it (its AGV, fire or cargo). Progress is
  // (distance now - distance from the slot's node) / the move's length: 1 on
  // a shortest path, -1 straight away. Zeros for an empty slot.
  const int listed = std::min(cfg_.max_incidents, static_cast<int>(order.size()));
  std::array<NodeId, EnvLimits::max_incidents_max> goal;
  for (int j = 0; j < listed; ++j) goal[j] = responder_node_near(c, incident_position(c, st, st.incidents[order[j]]));
  const MoveSlotLayout slots = move_slots();
  const size_t stride = static_cast<size_t>(slots.features);
  float* sv = v + slots.offset;
  std::fill(sv, sv + stride * cfg_.max_moves, 0.0f);
  const ActionOptions& opt = options_[i];
  const double edge_full = me.place.at_node() ? 0.0 : c.edge_length(me.place.edge);
  const auto distance_now = [&](const NodeDistances& to) {
    if (me.place.at_node()) return to[me.place.from];
    return std::min(to[me.place.from] + me.place.along, to[me.place.to] + edge_full - me.place.along);
  };
  // Progress of the move to `to` (`path` long) toward the nearest of `goals`.
  const auto progress = [&](std::span<const NodeId> goals, NodeId to, double path) {
    double now = std::numeric_limits<double>::infinity(), next = now;
    for (NodeId g : goals) {
      const NodeDistances& field = distances_to(g, ws);
      now = std::min(now, distance_now(field));
      next = std::min(next, field[to]);
    }
    const double gain = now - next;
    return std::isfinite(gain) && path > 1e-9 ? static_cast<float>(std::clamp(gain / path, -1.0, 1.0)) : 0.0f;
  };
  for (int k = 0; k < cfg_.max_moves && k < static_cast<int>(opt.moves.size()); ++k) {
    const NodeId to = opt.moves[k];
    const Vec2 p = L_.gp.nodes[to].pos;
    const Vec2 d = p - me.pos;
    const double len = norm(d);
    double path;
    if (me.place.at_node()) {
      const EdgeId e = c.edge_between(me.place.from, to);
      path = e.valid() ? c.edge_length(e) : len;
    } else {
      path = to == me.place.to ? edge_full - me.place.along : me.place.along;
    }
    bool occupied = false;
    for (const Agv& a : st.agvs) occupied |= distance(a.pos, p) < kOccupiedWithin;
    for (int j = 0; j < n_agents(); ++j) occupied |= j != i && distance(st.responders[j].pos, p) < kOccupiedWithin;
    bool incident = false;
    for (const Incident& inc : st.incidents) incident |= active(inc) && inc.node == to;
    float* f = sv + static_cast<size_t>(k) * stride;
    f[0] = static_cast<float>(len > 0 ? d.x / len : 0.0);
    f[1] = static_cast<float>(len > 0 ? d.y / len : 0.0);
    f[2] = static_cast<float>(path / (fs.x + fs.y));
    f[3] = incident ? 1.0f : 0.0f;
    f[4] = st.node_blocked[to] ? 1.0f : 0.0f;
    f[5] = occupied ? 1.0f : 0.0f;
    f[6] = progress(drop_nodes_, to, path);
    f[7] = progress({&c.depot_node, 1}, to, path);
    for (int j = 0; j < listed; ++j) f[kMoveFeatures + j] = progress({&goal[j], 1}, to, path);
  }
  // The mask, in the vector part and in its own buffer.
  float* mv = sv + stride * cfg_.max_moves;
  for (int k = 0; k < act_.count; ++k) {
    const bool ok = act_.allowed(k, options_[i]);
    mv[k] = ok ? 1.0f : 0.0f;
    if (mask) mask[k] = ok ? 1 : 0;
  }
}

MoveSlotLayout Env::move_slots() const {
  return {kAgentFeatures + static_cast<size_t>(kIncidentFeatures) * cfg_.max_incidents, cfg_.max_moves,
          kMoveFeatures + cfg_.max_incidents, act_.move0};
}

double Env::shaping_potential(std::span<const float> vectors) const {
  check_span(vectors, static_cast<size_t>(n_agents()) * vector_size(), "shaping_potential", "vectors",
             "agents x vector_size");
  double phi = 0;
  for (int i = 0; i < n_agents(); ++i) {
    const float* iv = vectors.data() + static_cast<size_t>(i) * vector_size() + kAgentFeatures;
    for (int k = 0; k < cfg_.max_incidents; ++k) {
      const float* f = iv + static_cast<size_t>(k) * kIncidentFeatures;
      if (f[0] != 1.0f) continue;  // absent, or failed (0.5)
      phi -= f[4];                 // listed nearest first: the first open one is the nearest
      break;
    }
  }
  return phi;
}

void Env::compute_costs(float* costs) const {
  const SimState& st = sim_.state();
  const double d = s_.responders.safe_distance;
  // Time (eq. 3.2), shared by the team: for each operation whose AGV an open
  // incident holds, by how many seconds t_m and the rest of the work overrun
  // the deadline.
  double late = 0;
  for (const Incident& inc : st.incidents) {
    if (!active(inc) || !inc.agv.valid()) continue;
    const Agv& a = st.agvs[inc.agv];
    if (a.task == kNone) continue;
    const Task& t = st.tasks[a.task];
    const double t_m = inc.type == IncidentType::device_failure
                           ? std::max(0.0, s_.incidents.response_time - inc.work) / std::max(1, inc.responders_present)
                           : s_.incidents.response_time;
    const double rest = std::max(0.0, t.expected - t.spent(st.time));
    late += std::max(0.0, st.time + t_m + rest - t.deadline) / std::max(1.0, t.expected);
  }
  for (int i = 0; i < n_agents(); ++i) {
    const Vec2 p = st.responders[i].pos;
    double safe = 0;
    for (const Agv& a : st.agvs) safe += std::max(0.0, d - distance(p, a.pos));
    for (int j = 0; j < n_agents(); ++j)
      if (j != i) safe += std::max(0.0, d - distance(p, st.responders[j].pos));
    costs[i * kCostKinds + kCostSafeDistance] = static_cast<float>(safe);
    costs[i * kCostKinds + kCostTime] = static_cast<float>(late);
    costs[i * kCostKinds + kCostResource] = 0;
  }
}

void Env::state(std::span<float> out, EnvWorkspace& ws) const {
  check_span(out, state_size(), "Env::state", "out", "state_size");
  // Each agent's vector part, recomputed from the current state.
  for (int i = 0; i < n_agents(); ++i)
    observe_agent(i, nullptr, out.data() + static_cast<size_t>(i) * vector_size(), nullptr, ws);
  const SimState& st = sim_.state();
  float* e = out.data() + static_cast<size_t>(n_agents()) * vector_size();
  const double total = std::max<size_t>(1, st.tasks.size());
  e[0] = static_cast<float>(st.time / s_.episode.duration);
  e[1] = static_cast<float>(st.counters.ops_done / total);
  e[2] = static_cast<float>(st.counters.ops_late / total);
  e[3] = static_cast<float>(st.counters.incidents_open / std::max(1.0, double(cfg_.max_incidents)));
  e[4] = static_cast<float>(st.counters.incidents_resolved / std::max(1.0, double(s_.incidents.count)));
  e[5] = static_cast<float>(sim_.context().total_goods_value > 0 ? st.counters.loss_value / sim_.context().total_goods_value : 0.0);
}

void Env::stacked_grids(std::span<float> out, EnvWorkspace&) const {
  check_span(out, n_agents() * grid_size(), "Env::stacked_grids", "out", "agents x channels x n x n");
  for (int i = 0; i < n_agents(); ++i) observe_grid(i, out.data() + static_cast<size_t>(i) * grid_size());
}

void Env::state(std::span<float> out) const {
  EnvWorkspace ws;
  state(out, ws);
}

void Env::stacked_grids(std::span<float> out) const {
  EnvWorkspace ws;
  stacked_grids(out, ws);
}

void Env::constraint_matrix(std::span<uint8_t> out) const {
  EnvWorkspace ws;
  constraint_matrix(out, ws);
}

void Env::graph_snapshot(std::span<float> out) const {
  check_span(out, node_count() * kNodeFeatures, "Env::graph_snapshot", "out", "nodes x node features");
  float* f = out.data();
  const SimContext& c = sim_.context();
  const SimState& st = sim_.state();
  const size_t nn = L_.gp.nodes.size();
  std::fill(f, f + nn * kNodeFeatures, 0.0f);
  for (size_t s = 0; s < s_.shelves.size(); ++s) f[L_.gp.shelf_node[s].index() * kNodeFeatures + 0] += static_cast<float>(st.shelf_goods[s]);
  const double ign = s_.fire.ignition_temperature;
  for (size_t k = 0; k < nn; ++k) {
    float* n = f + k * kNodeFeatures;
    const double w0 = L_.gp.nodes[k].w;
    n[0] = w0 > 0 ? n[0] / static_cast<float>(w0) : 0.0f;
    n[1] = static_cast<float>(c.total_goods_value > 0 ? st.node_loss[k] / c.total_goods_value : 0.0);
    const double T = (st.fire.warm || st.fire.total_hrr > 0) ? temperature_at(c, st, L_.gp.nodes[k].pos) : c.k.ambient;
    n[2] = static_cast<float>(std::clamp((T - c.k.ambient) / (ign - c.k.ambient), 0.0, 1.0));
    n[3] = st.node_blocked[k];
  }
  for (const Incident& inc : st.incidents) {
    if (!active(inc)) continue;
    f[inc.node.index() * kNodeFeatures + 4] = 1;
    f[inc.node.index() * kNodeFeatures + 5] = static_cast<float>(1 + static_cast<int>(inc.type)) / 3.0f;
  }
  for (const Agv& a : st.agvs) f[agv_gp_node(c, a).index() * kNodeFeatures + 6] += 1;
}

void Env::constraint_entities(int i, EnvWorkspace& ws) const {
  const SimContext& c = sim_.context();
  const SimState& st = sim_.state();
  const int n = cfg_.grid;
  const double half = 0.5 * (n - 1), cell = cfg_.cell, d = s_.responders.safe_distance;
  const Vec2 me = st.responders[i].pos;
  std::vector<ConstraintEntity>& out = ws.entities;
  out.clear();
  const auto add = [&](ConstraintKind kind, int32_t id, Vec2 p) {
    const int x = static_cast<int>(std::lround((p.x - me.x) / cell + half));
    const int y = static_cast<int>(std::lround((p.y - me.y) / cell + half));
    if (x >= 0 && y >= 0 && x < n && y < n) out.push_back({kind, id, x, y, distance(p, me)});
  };
  // Space (eq. 3.3): devices and other responders closer than d.
  for (size_t j = 0; j < st.agvs.size(); ++j)
    if (distance(st.agvs[j].pos, me) < d) add(ConstraintKind::keep_from_agv, static_cast<int32_t>(j), st.agvs[j].pos);
  for (int j = 0; j < n_agents(); ++j)
    if (j != i && distance(st.responders[j].pos, me) < d) add(ConstraintKind::keep_from_responder, j, st.responders[j].pos);
  // Burning cells of the local grid.
  const Grid& g = c.L.raster.grid;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const Vec2 p = me + Vec2{(x - half) * cell, (y - half) * cell};
      int rx, ry;
      if (g.cell_of(p, rx, ry) && st.fire.cluster[g.index(rx, ry)] >= 0)
        out.push_back({ConstraintKind::avoid_fire, -1, x, y, distance(p, me)});
    }
  // Nodes that fallen cargo blocks.
  for (size_t k = 0; k < L_.gp.nodes.size(); ++k)
    if (st.node_blocked[k]) add(ConstraintKind::avoid_blocked, -1, L_.gp.nodes[k].pos);
  // Time (eq. 3.2): a stopped AGV whose operation's deadline is at risk.
  for (size_t j = 0; j < st.agvs.size(); ++j) {
    const Agv& a = st.agvs[j];
    if (!a.failed || a.task == kNone) continue;
    const Task& t = st.tasks[a.task];
    if (st.time > t.deadline - t.expected) add(ConstraintKind::hurry_agv, static_cast<int32_t>(j), a.pos);
  }
  std::stable_sort(out.begin(), out.end(), [](const ConstraintEntity& a, const ConstraintEntity& b) {
    return a.kind != b.kind ? a.kind < b.kind : a.distance < b.distance;
  });
}

void Env::constraint_matrix(std::span<uint8_t> mc, EnvWorkspace& ws) const {
  const size_t nn = static_cast<size_t>(cfg_.grid) * cfg_.grid;
  check_span(mc, n_agents() * nn, "Env::constraint_matrix", "out", "agents x n x n");
  std::fill(mc.begin(), mc.end(), 0);
  for (int i = 0; i < n_agents(); ++i) {
    constraint_entities(i, ws);
    for (const ConstraintEntity& e : ws.entities) mc[i * nn + static_cast<size_t>(e.y) * cfg_.grid + e.x] = 1;
  }
}

double Env::constraint_threshold() const {
  return std::floor(cfg_.unsafe_budget * s_.episode.duration / s_.episode.decision_interval);
}

double Env::constraint_allowance() const { return std::max(0.0, constraint_threshold() - unsafe_decisions_); }

}  // namespace wire::engine
