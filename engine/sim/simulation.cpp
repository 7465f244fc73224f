#include "engine/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "engine/sim/cargo.hpp"
#include "engine/sim/fire.hpp"
#include "engine/sim/trace.hpp"
#include "engine/sim/incidents.hpp"
#include "engine/sim/operations.hpp"

namespace wire::engine {

Simulation::Simulation(ModelPtr model) : model_(std::move(model)), ctx_(model_->context) {
  const Scenario& s = ctx_.s;
  substeps_ = std::max(1, static_cast<int>(std::lround(s.episode.decision_interval * s.episode.physics_rate)));
  reset(s.seed);
}

Simulation::~Simulation() = default;

void Simulation::reset(uint64_t seed) {
  const Scenario& s = ctx_.s;
  const Layout& L = ctx_.L;
  const PhysicsSettings settings{s.episode.physics_rate, 10, 9.81};
  world_ = std::make_unique<PhysicsWorld>(settings);
  st_ = SimState{};
  st_.trace.on = trace_;
  st_.traffic.ghosts = ghosts_;
  rng_.reseed(seed);
  Rng task_rng = rng_.fork(1), incident_rng = rng_.fork(2);
  const size_t nn = L.gp.nodes.size(), ne = L.gp.edges.size();
  st_.node_loss.assign(nn, 0);
  st_.node_blocked.assign(nn, 0);
  st_.edge_blocked.assign(ne, 0);
  const size_t lanes_n = L.lanes.g.nodes.size(), lanes_e = L.lanes.g.edges.size();
  st_.lane_node_blocked.assign(lanes_n, 0);
  st_.lane_edge_blocked.assign(lanes_e, 0);
  st_.node_holder.assign(lanes_n, kNone);
  st_.edge_holder.assign(lanes_e, kNone);
  st_.vf_ever.assign(nn, 0);

  world_->add_floor(s.floor.size);
  // The scenery's shapes are built once, in a world of their own, and given
  // to every episode's world alike (3,200 shelves rebuilt were 14 % of a busy
  // hall's episode).
  if (!scenery_) {
    PhysicsWorld builder(settings);
    build_scenery(ctx_, builder);
    scenery_ = builder.scenery();
  }
  world_->add_scenery(scenery_);
  stock_shelves(ctx_, st_);
  place_agvs(ctx_, st_, *world_);
  place_responders(ctx_, st_, *world_);
  init_fire(ctx_, st_);
  generate_tasks(ctx_, st_, task_rng);
  schedule_incidents(ctx_, st_, incident_rng);
  pair_close_.assign(st_.responders.size() * st_.agvs.size(), 0);
  static_tests_.assign(st_.agvs.size(), StaticTest{});
  nothing_blocked_ = false;
  done_ = false;
  next_dispatch_ = next_fire_ = next_block_ = 0;
  last_loss_frac_ = 0;
}

double Simulation::step(const std::vector<ResponderAction>& actions) { return step(actions, nullptr); }

double Simulation::step(const std::vector<ResponderAction>& actions, FnRef<void()> each_physics_step) {
  if (done_) return 0;
  begin_decision(ctx_, st_, *world_, actions, scratch_.options);
  for (int i = 0; i < substeps_ && !done_; ++i) {
    physics_step();
    if (each_physics_step) each_physics_step();
  }
  if (!done_ && st_.time >= ctx_.s.episode.duration - 1e-9) finish();

  // eq. 3.12 with R_loss = -grad f * exp(-f), f the share of the warehouse's
  // goods value destroyed, in percent (docs/model.md).
  const RewardDef& rw = ctx_.s.reward;
  const double f = ctx_.total_goods_value > 0 ? 100.0 * st_.counters.loss_value / ctx_.total_goods_value : 0.0;
  const double r_loss = -(f - last_loss_frac_) * std::exp(-f);
  last_loss_frac_ = f;
  const double r = rw.alpha * st_.pending.succ + rw.beta * st_.pending.work + rw.gamma * r_loss;
  st_.pending = {};
  st_.counters.reward += r;
  return r;
}

void Simulation::physics_step() {
  const double dt = world_->time_step();
  drive_responders(ctx_, st_, *world_, dt);
  drive_agvs(ctx_, st_, scratch_, *world_, dt);
  world_->step();
  ++st_.step;
  st_.time = static_cast<double>(st_.step) * dt;

  start_due_incidents(ctx_, st_, *world_, rng_);
  if (st_.time >= next_dispatch_) {
    dispatch_tasks(ctx_, st_, scratch_);
    judge_deadlines(ctx_, st_, false);
    next_dispatch_ += ctx_.k.dispatch_period;
  }
  if (st_.time >= next_fire_) {
    step_fire(ctx_, st_, *world_, ctx_.k.fire_dt, scratch_);
    chain_fires(ctx_, st_, *world_, scratch_.ignited);
    update_incidents(ctx_, st_, *world_, ctx_.k.fire_dt);
    next_fire_ += ctx_.k.fire_dt;
  }
  if (st_.time >= next_block_) {
    update_blocking();
    next_block_ += ctx_.k.blocking_period;
    // A NaN or a blow-up ends the episode with a report, not a crash.
    const BodyId bad = world_->first_non_finite();
    if (bad != kNoBody) {
      st_.blew_up = true;
      st_.blow_up_message = "physics blew up at step " + std::to_string(st_.step) + " (t = " +
                            std::to_string(st_.time) + " s): body " + std::to_string(bad.value()) +
                            " has a non-finite or runaway pose";
      finish();
      return;
    }
  }
  count_distances(dt);
}

namespace {
// Marks the nodes and edges of g a box at p blocks: within `reach` of it.
void mark_blocked(const OperationGraph& g, Vec2 p, double reach, IdVec<NodeId, uint8_t>& nodes, IdVec<EdgeId, uint8_t>& edges) {
  for (size_t n = 0; n < g.nodes.size(); ++n)
    if (distance(g.nodes[n].pos, p) < reach) nodes[n] = 1;
  for (size_t e = 0; e < g.edges.size(); ++e) {
    const auto& path = g.edges[e].path;
    for (size_t k = 1; k < path.size(); ++k)
      if (point_segment_distance(p, path[k - 1], path[k]) < reach) {
        edges[e] = 1;
        break;
      }
  }
}
}  // namespace

void Simulation::update_blocking() {
  // No cargo on the floor now nor at the last update: nothing blocks, and
  // nothing is to be walked (the hall's 20,000 lane places every 0.5 s).
  if (st_.floor_cargo.empty() && nothing_blocked_) return;
  nothing_blocked_ = st_.floor_cargo.empty();
  const Grid& g = ctx_.L.raster.grid;
  const auto signature = [&] {  // of what blocks AGVs: the fleet plans again when it changes
    uint64_t h = 0;
    for (uint8_t b : st_.lane_node_blocked) h = h * 31 + b;
    for (uint8_t b : st_.lane_edge_blocked) h = h * 31 + b;
    return h;
  };
  const uint64_t before = signature();
  for (auto* v : {&st_.node_blocked, &st_.lane_node_blocked}) std::fill(v->begin(), v->end(), 0);
  for (auto* v : {&st_.edge_blocked, &st_.lane_edge_blocked}) std::fill(v->begin(), v->end(), 0);
  for (const auto& fc : st_.floor_cargo) {
    if (!world_->exists(fc.body)) continue;
    const BodyState b = world_->state(fc.body);
    if (b.asleep) world_->settle(fc.body);  // at rest: no more cost per step
    const Vec2 p{b.pos.x, b.pos.y};
    int x, y;
    if (b.pos.z > 1.0 || !g.cell_of(p, x, y) || ctx_.L.raster.solid(g.index(x, y))) continue;  // still on a shelf
    const double reach = ctx_.cargo_reach(fc.type);
    mark_blocked(ctx_.L.gp, p, reach, st_.node_blocked, st_.edge_blocked);
    mark_blocked(ctx_.L.lanes.g, p, reach, st_.lane_node_blocked, st_.lane_edge_blocked);
  }
  if (signature() != before) st_.replan = true, ++st_.blocking_version;
  if (!st_.trace.on) return;
  // Operations held up by fallen cargo on their way, and set free again.
  for (size_t i = 0; i < st_.agvs.size(); ++i) {
    Agv& a = st_.agvs[i];
    bool blocked = false;
    if (a.task.valid())
      for (NodeId n : a.route) blocked |= st_.lane_node_blocked[n] != 0;
    if (blocked == a.route_blocked) continue;
    a.route_blocked = blocked;
    if (blocked) a.blocked_task = a.task;
    TraceEvent e{st_.time, blocked ? TraceKind::op_blocked : TraceKind::op_released};
    e.count = a.blocked_task.valid() ? static_cast<int>(a.blocked_task.value()) : -1;
    e.where = static_cast<int>(i);
    record(st_, e);
  }
}

void Simulation::count_distances(double dt) {
  // eq. 3.3: every responder keeps d from every device (AGV).
  const double d = ctx_.s.responders.safe_distance;
  const size_t na = st_.agvs.size(), nr = st_.responders.size();
  for (size_t i = 0; i < nr; ++i) {
    const Vec2 p = st_.responders[i].pos;
    for (size_t j = 0; j < na; ++j) {
      const Vec2 q = st_.agvs[j].pos;
      uint8_t& close = pair_close_[i * na + j];
      const bool now = closer_than(p, q, d);
      if (now) st_.counters.safe_distance_seconds += dt;
      if (now && !close) ++st_.counters.safe_distance_breaches;
      close = now;
    }
  }
  // AGVs never touch under the reservations: check footprints.
  const Vec2 fs{ctx_.s.fleet.size.x, ctx_.s.fleet.size.y};
  const double reach = std::hypot(fs.x, fs.y);
  for (size_t i = 0; i < na; ++i)
    for (size_t j = i + 1; j < na; ++j) {
      if (farther_than(st_.agvs[i].pos, st_.agvs[j].pos, reach)) continue;
      const double depth = rect_penetration(st_.agvs[i].pos, fs, st_.agvs[i].yaw, st_.agvs[j].pos, fs, st_.agvs[j].yaw);
      st_.counters.min_agv_gap = std::min(st_.counters.min_agv_gap, -depth);
      if (depth > 1e-3) ++st_.counters.agv_contacts;
    }
  // Nor AGVs and solids (SimContext::rect_hits_solid). The solids never
  // move: an AGV standing where it was last tested (parked, handling,
  // waiting) has the same answer, and costs no cells.
  const Grid& g = ctx_.L.raster.grid;
  for (size_t i = 0; i < na; ++i) {
    const Agv& a = st_.agvs[i];
    StaticTest& known = static_tests_[i];
    if (known.pos.x == a.pos.x && known.pos.y == a.pos.y && known.yaw == a.yaw) {
      if (known.hit) ++st_.counters.agv_static_contacts;
      continue;
    }
    known = {a.pos, a.yaw, false};
    // Far from every solid (the raster's clearance, less the most its
    // centre-to-centre measure and a cell's half diagonal can hide): no cell
    // under the footprint is a solid's.
    int cx, cy;
    if (g.cell_of(a.pos, cx, cy) && ctx_.L.raster.clearance[g.index(cx, cy)] - g.cell - 1e-4 > 0.5 * reach) continue;
    if (ctx_.rect_hits_solid(a.pos, fs, a.yaw, 1e-3)) {
      ++st_.counters.agv_static_contacts;  // one count per AGV and step
      known.hit = true;
    }
  }
  // Nor do responders and AGVs (avoidance.hpp).
  const Vec2 rs{ctx_.s.responders.size.x, ctx_.s.responders.size.y};
  const double rreach = 0.5 * (reach + std::hypot(rs.x, rs.y));
  for (const Responder& r : st_.responders)
    for (const Agv& a : st_.agvs)
      if (closer_than(r.pos, a.pos, rreach) && rect_penetration(r.pos, rs, r.yaw, a.pos, fs, a.yaw) > 1e-3)
        ++st_.counters.responder_contacts;
}

void Simulation::finish() {
  judge_deadlines(ctx_, st_, true);
  finish_incidents(ctx_, st_);
  done_ = true;
}

}  // namespace wire::engine
