#include "engine/env/env.hpp"

#include <algorithm>
#include <cmath>

#include "engine/sim/fire.hpp"
#include "engine/sim/incidents.hpp"
#include "engine/sim/motion.hpp"

namespace wire::engine {

const char* channel_name(int ch) {
  static const char* names[kGridChannels] = {"solid",       "agv_moving",  "agv_stopped", "responder", "cargo",
                                             "fire",        "incident_a",  "incident_b",  "incident_c", "node"};
  return ch >= 0 && ch < kGridChannels ? names[ch] : "?";
}

namespace {

constexpr int kAgentFeatures = 9;      // position 2, velocity 2, extinguishant, cargo, node position 2, at node
constexpr int kIncidentFeatures = 10;  // present, type 3, distance, direction 2, severity, responders, age
constexpr int kEpisodeFeatures = 6;

}  // namespace

Env::Env(const Scenario& s, const Layout& L, const EnvConfig& cfg)
    : s_(s), L_(L), cfg_(cfg), sim_(s, L), n_agents_(s.responders.count) {
  act_.stay = 0;
  act_.move0 = 1;
  act_.respond = 1 + cfg_.max_moves;
  act_.pickup = act_.respond + 1;
  act_.drop = act_.pickup + 1;
  act_.count = act_.drop + 1;
  vector_size_ = kAgentFeatures + static_cast<size_t>(kIncidentFeatures) * cfg_.max_incidents + act_.count;
  state_size_ = vector_size_ * n_agents_ + kEpisodeFeatures;
  actions_.resize(n_agents_);
  options_.resize(n_agents_);
  exhaust_before_.resize(n_agents_);
  tank_before_.resize(n_agents_);
  relaxed_.resize(n_agents_);
  violations_.assign(n_agents_, {0, 0, 0});
}

void Env::reset(uint64_t seed, float* obs, uint8_t* masks) {
  sim_.reset(seed);
  violations_.assign(n_agents_, {0, 0, 0});
  observe(obs, masks);
}

StepInfo Env::step(const int32_t* a, float* obs, uint8_t* masks, float* rewards, float* costs, uint8_t* dones) {
  for (int i = 0; i < n_agents_; ++i) {
    const ActionOptions& o = options_[i];
    const int k = a[i];
    ResponderAction ra;
    if (k >= act_.move0 && k < act_.move0 + cfg_.max_moves && k - act_.move0 < static_cast<int>(o.moves.size()))
      ra = {ActionKind::move, o.moves[k - act_.move0]};
    else if (k == act_.respond)
      ra = {ActionKind::respond, kNoNode};
    else if (k == act_.pickup)
      ra = {ActionKind::pickup, kNoNode};
    else if (k == act_.drop)
      ra = {ActionKind::drop, kNoNode};
    actions_[i] = ra;  // anything else, or not allowed now, is stay (the simulation checks again)
  }
  for (int i = 0; i < n_agents_; ++i) {
    exhaust_before_[i] = sim_.state().responders[i].exhaustions;
    tank_before_[i] = sim_.state().responders[i].extinguishant;
  }
  StepInfo info;
  info.team_reward = sim_.step(actions_);
  for (int i = 0; i < n_agents_; ++i) rewards[i] = static_cast<float>(info.team_reward);
  compute_costs(costs);
  // Resource: extinguishant sprayed (as a share of a full tank) and exhaustions.
  for (int i = 0; i < n_agents_; ++i) {
    const Responder& r = sim_.state().responders[i];
    const double used = std::max(0.0, tank_before_[i] - r.extinguishant);
    costs[i * kCostKinds + kCostResource] =
        static_cast<float>(used / s_.responders.extinguishant + (r.exhaustions - exhaust_before_[i]));
    for (int k = 0; k < kCostKinds; ++k)
      if (costs[i * kCostKinds + k] > 0) ++violations_[i][k];
  }
  info.done = sim_.done();
  info.time = sim_.state().time;
  info.blew_up = sim_.state().blew_up;
  info.incidents_open = sim_.state().counters.incidents_open;
  for (int i = 0; i < n_agents_; ++i) dones[i] = info.done ? 1 : 0;
  observe(obs, masks);
  return info;
}

StepInfo Env::step_relaxed(const float* probs, float* obs, uint8_t* masks, float* rewards, float* costs, uint8_t* dones) {
  std::vector<int32_t>& a = relaxed_;
  std::fill(a.begin(), a.end(), act_.stay);
  // The masks of the current observation are those options_ hold.
  for (int i = 0; i < n_agents_; ++i) {
    const ActionOptions& o = options_[i];
    float best = -1e30f;
    for (int k = 0; k < act_.count; ++k) {
      bool allowed = k == act_.stay || (k >= act_.move0 && k < act_.move0 + cfg_.max_moves &&
                                        k - act_.move0 < static_cast<int>(o.moves.size()));
      allowed |= (k == act_.respond && o.respond != kNone) || (k == act_.pickup && o.pickup != kNoBody) ||
                 (k == act_.drop && o.drop);
      const float p = probs[static_cast<size_t>(i) * act_.count + k];
      if (allowed && p > best) {
        best = p;
        a[i] = k;
      }
    }
  }
  return step(a.data(), obs, masks, rewards, costs, dones);
}

void Env::observe(float* obs, uint8_t* masks) {
  for (int i = 0; i < n_agents_; ++i) {
    action_options(sim_.context(), sim_.state(), sim_.world(), i, options_[i]);
    observe_agent(i, obs + static_cast<size_t>(i) * obs_size(), masks + static_cast<size_t>(i) * act_.count);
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

void Env::observe_agent(int i, float* obs, uint8_t* mask) const {
  const SimContext& c = sim_.context();
  const SimState& st = sim_.state();
  const Responder& me = st.responders[i];
  const int n = cfg_.grid;
  const double half = 0.5 * (n - 1);
  float* grid = obs;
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
  for (int j = 0; j < n_agents_; ++j)
    if (j != i && distance(st.responders[j].pos, me.pos) < reach + resp_r)
      stamp(grid, me.pos, st.responders[j].pos, resp_r, kChResponder, 1);
  for (const auto& fc : st.floor_cargo) {
    if (!cargo_in_the_way(c, sim_.world(), fc.body)) continue;
    const BodyState b = sim_.world().state(fc.body);
    const Vec2 p{b.pos.x, b.pos.y};
    if (distance(p, me.pos) < reach) stamp(grid, me.pos, p, 0.0, kChCargo, 1);
  }
  for (const Incident& inc : st.incidents) {
    if (inc.state != IncidentState::open) continue;
    const Vec2 p = incident_position(c, st, inc);
    if (distance(p, me.pos) < reach) stamp(grid, me.pos, p, 0.5 * cfg_.cell, kChIncidentA + static_cast<int>(inc.type), 1);
  }
  for (size_t k = 0; k < L_.gp.nodes.size(); ++k) {
    const Vec2 p = L_.gp.nodes[k].pos;
    if (L_.responder_reachable[k] && std::abs(p.x - me.pos.x) < reach && std::abs(p.y - me.pos.y) < reach)
      stamp(grid, me.pos, p, 0.0, kChNode, 1);
  }

  // Vector part.
  float* v = obs + grid_size();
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
  // Open incidents, nearest by path first.
  const auto reachable = [&](NodeId x) { return L_.responder_reachable[x] != 0; };
  L_.gp.distances_from(node, node_dist_, reachable);
  incident_order_.clear();
  for (size_t k = 0; k < st.incidents.size(); ++k)
    if (st.incidents[k].state == IncidentState::open) incident_order_.push_back(static_cast<int32_t>(k));
  std::stable_sort(incident_order_.begin(), incident_order_.end(), [&](int32_t a, int32_t b) {
    return node_dist_[st.incidents[a].node] < node_dist_[st.incidents[b].node];
  });
  float* iv = v + kAgentFeatures;
  std::fill(iv, iv + static_cast<size_t>(kIncidentFeatures) * cfg_.max_incidents, 0.0f);
  for (int k = 0; k < cfg_.max_incidents && k < static_cast<int>(incident_order_.size()); ++k) {
    const Incident& inc = st.incidents[incident_order_[k]];
    float* f = iv + static_cast<size_t>(k) * kIncidentFeatures;
    const Vec2 p = incident_position(c, st, inc);
    const Vec2 d = p - me.pos;
    const double len = norm(d);
    const double dist = node_dist_[inc.node];
    f[0] = 1;
    f[1 + static_cast<int>(inc.type)] = 1;
    f[4] = static_cast<float>(std::isfinite(dist) ? dist / (fs.x + fs.y) : 2.0);
    f[5] = static_cast<float>(len > 0 ? d.x / len : 0.0);
    f[6] = static_cast<float>(len > 0 ? d.y / len : 0.0);
    f[7] = static_cast<float>(1.0 - inc.p[0]);
    f[8] = static_cast<float>(static_cast<double>(inc.responders_present) / n_agents_);
    f[9] = static_cast<float>((st.time - inc.onset) / s_.episode.duration);
  }
  // The mask, in the observation and in its own buffer.
  const ActionOptions& o = options_[i];
  std::fill(mask, mask + act_.count, 0);
  mask[act_.stay] = 1;
  for (int k = 0; k < cfg_.max_moves && k < static_cast<int>(o.moves.size()); ++k) mask[act_.move0 + k] = 1;
  mask[act_.respond] = o.respond != kNone;
  mask[act_.pickup] = o.pickup != kNoBody;
  mask[act_.drop] = o.drop;
  float* mv = iv + static_cast<size_t>(kIncidentFeatures) * cfg_.max_incidents;
  for (int k = 0; k < act_.count; ++k) mv[k] = mask[k];
}

void Env::compute_costs(float* costs) {
  const SimState& st = sim_.state();
  const double d = s_.responders.safe_distance;
  // Time (eq. 3.2), shared by the team: for each operation whose AGV an open
  // incident holds, by how many seconds t_m and the rest of the work overrun
  // the deadline.
  double late = 0;
  for (const Incident& inc : st.incidents) {
    if (inc.state != IncidentState::open || inc.agv < 0) continue;
    const Agv& a = st.agvs[inc.agv];
    if (a.task == kNone) continue;
    const Task& t = st.tasks[a.task];
    const double t_m = inc.type == IncidentType::device_failure
                           ? std::max(0.0, s_.incidents.response_time - inc.work) / std::max(1, inc.responders_present)
                           : s_.incidents.response_time;
    const double rest = std::max(0.0, t.expected - t.spent(st.time));
    late += std::max(0.0, st.time + t_m + rest - t.deadline) / std::max(1.0, t.expected);
  }
  for (int i = 0; i < n_agents_; ++i) {
    const Vec2 p = st.responders[i].pos;
    double safe = 0;
    for (const Agv& a : st.agvs) safe += std::max(0.0, d - distance(p, a.pos));
    for (int j = 0; j < n_agents_; ++j)
      if (j != i) safe += std::max(0.0, d - distance(p, st.responders[j].pos));
    costs[i * kCostKinds + kCostSafeDistance] = static_cast<float>(safe);
    costs[i * kCostKinds + kCostTime] = static_cast<float>(late);
    costs[i * kCostKinds + kCostResource] = 0;
  }
}

void Env::state(float* out) const {
  // Each agent's vector part is recomputed here from the current state.
  std::vector<float> obs(obs_size());
  std::vector<uint8_t> mask(act_.count);
  for (int i = 0; i < n_agents_; ++i) {
    observe_agent(i, obs.data(), mask.data());
    std::copy(obs.begin() + static_cast<long>(grid_size()), obs.end(), out + static_cast<size_t>(i) * vector_size_);
  }
  const SimState& st = sim_.state();
  float* e = out + static_cast<size_t>(n_agents_) * vector_size_;
  const double total = std::max<size_t>(1, st.tasks.size());
  e[0] = static_cast<float>(st.time / s_.episode.duration);
  e[1] = static_cast<float>(st.counters.ops_done / total);
  e[2] = static_cast<float>(st.counters.ops_late / total);
  e[3] = static_cast<float>(st.counters.incidents_open / std::max(1.0, double(cfg_.max_incidents)));
  e[4] = static_cast<float>(st.counters.incidents_resolved / std::max(1.0, double(s_.incidents.count)));
  e[5] = static_cast<float>(sim_.context().total_goods_value > 0 ? st.counters.loss_value / sim_.context().total_goods_value : 0.0);
}

void Env::stacked_grids(float* out) const {
  std::vector<float> obs(obs_size());
  std::vector<uint8_t> mask(act_.count);
  for (int i = 0; i < n_agents_; ++i) {
    observe_agent(i, obs.data(), mask.data());
    std::copy(obs.begin(), obs.begin() + static_cast<long>(grid_size()), out + static_cast<size_t>(i) * grid_size());
  }
}

void Env::graph_snapshot(float* f) const {
  const SimContext& c = sim_.context();
  const SimState& st = sim_.state();
  const size_t nn = L_.gp.nodes.size();
  std::fill(f, f + nn * kNodeFeatures, 0.0f);
  for (size_t s = 0; s < s_.shelves.size(); ++s) f[L_.gp.shelf_node[s] * kNodeFeatures + 0] += static_cast<float>(st.shelf_goods[s]);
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
    if (inc.state != IncidentState::open) continue;
    f[inc.node * kNodeFeatures + 4] = 1;
    f[inc.node * kNodeFeatures + 5] = static_cast<float>(1 + static_cast<int>(inc.type)) / 3.0f;
  }
  for (const Agv& a : st.agvs) f[nearest_node(c, a.place) * kNodeFeatures + 6] += 1;
}

void Env::constraint_matrix(uint8_t* mc) const {
  const SimContext& c = sim_.context();
  const SimState& st = sim_.state();
  const int n = cfg_.grid;
  const double half = 0.5 * (n - 1), d = s_.responders.safe_distance;
  std::vector<float> grid(static_cast<size_t>(n) * n);
  for (int i = 0; i < n_agents_; ++i) {
    std::fill(grid.begin(), grid.end(), 0.0f);
    const Vec2 me = st.responders[i].pos;
    // stamp() writes channel-major; use channel 0 of a one-channel grid.
    const auto mark = [&](Vec2 p, double r) { stamp(grid.data(), me, p, r, 0, 1); };
    for (const Agv& a : st.agvs) {
      bool at_risk = false;
      if (a.failed && a.task != kNone) at_risk = st.time > st.tasks[a.task].deadline - st.tasks[a.task].expected;
      if (distance(a.pos, me) < d || at_risk) mark(a.pos, 0.0);
    }
    for (int j = 0; j < n_agents_; ++j)
      if (j != i && distance(st.responders[j].pos, me) < d) mark(st.responders[j].pos, 0.0);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const Vec2 p = me + Vec2{(x - half) * cfg_.cell, (y - half) * cfg_.cell};
        int rx, ry;
        if (c.L.raster.grid.cell_of(p, rx, ry) && st.fire.cluster[c.L.raster.grid.index(rx, ry)] >= 0)
          grid[static_cast<size_t>(y) * n + x] = 1;
      }
    for (size_t k = 0; k < L_.gp.nodes.size(); ++k)
      if (st.node_blocked[k]) mark(L_.gp.nodes[k].pos, 0.0);
    for (size_t k = 0; k < grid.size(); ++k) mc[static_cast<size_t>(i) * n * n + k] = grid[k] > 0 ? 1 : 0;
  }
}

int32_t Env::action_index(int i, const ResponderAction& a) const {
  const ActionOptions& o = options_[i];
  switch (a.kind) {
    case ActionKind::move:
      for (int k = 0; k < cfg_.max_moves && k < static_cast<int>(o.moves.size()); ++k)
        if (o.moves[k] == a.target) return act_.move0 + k;
      return act_.stay;
    case ActionKind::respond: return o.respond != kNone ? act_.respond : act_.stay;
    case ActionKind::pickup: return o.pickup != kNoBody ? act_.pickup : act_.stay;
    case ActionKind::drop: return o.drop ? act_.drop : act_.stay;
    case ActionKind::stay: break;
  }
  return act_.stay;
}

double Env::constraint_threshold() const {
  return std::floor(cfg_.unsafe_budget * s_.episode.duration / s_.episode.decision_interval);
}

}  // namespace wire::engine
