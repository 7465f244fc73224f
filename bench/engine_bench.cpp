// The engine beside bare Bullet holding the same bodies (layout A 3x6): the
// world's step, the whole simulation with the greedy policy, memory, AGV
// traffic at saturated demand beside AGVs that never meet, and a 3,200-shelf
// hall with and without its 51,200 stored goods.
//
//   build/bench/engine_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <unistd.h>

#include <fstream>
#include <memory>
#include <vector>

#include "bench/bare_world.hpp"
#include "engine/policy/policy.hpp"
#include "engine/scenario/scenario.hpp"
#include "engine/scenario/synthetic_layout.hpp"
#include "engine/sim/cargo.hpp"
#include "engine/sim/simulation.hpp"

namespace {

using namespace wire::engine;
using wire::bench::BareWorld;
using wire::bench::fx;

void BM_BareBullet(benchmark::State& state) {
  BareWorld w;
  long i = 0;
  for (auto _ : state) w.step(i++);
  state.counters["bodies"] = static_cast<double>(w.bodies());
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(i), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareBullet)->Unit(benchmark::kMicrosecond);

// wire's Bullet world of a reset episode, stepped with its AGVs moved the
// same way (no systems): the wrapper's overhead.
void BM_EngineWorld(benchmark::State& state) {
  Simulation sim(fx().model);
  PhysicsWorld& w = sim.physics_for_testing();
  std::vector<BodyId> movers;
  for (const Agv& a : sim.state().agvs) movers.push_back(a.body);
  for (const Responder& r : sim.state().responders) movers.push_back(r.body);
  long i = 0;
  for (auto _ : state) {
    for (size_t k = 0; k < movers.size(); ++k) {
      const double a = 0.002 * i + 0.5 * k;
      w.set_kinematic_pose(movers[k], {20 + 15 * std::cos(a), 12 + 10 * std::sin(a), 0.2}, a);
    }
    w.step();
    ++i;
  }
  state.counters["bodies"] = static_cast<double>(w.body_count());
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(i), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EngineWorld)->Unit(benchmark::kMicrosecond);

// The whole simulation: operations, incidents, fire, responders (greedy), one
// decision (60 physics steps) per iteration; episodes reset when done.
void BM_SimulationGreedy(benchmark::State& state) {
  Simulation sim(fx().model);
  HeuristicPolicy policy(PolicyKind::greedy);
  uint64_t seed = 1;
  long decisions = 0;
  double plan_s = 0;  // the traffic planner's wall time, summed over episodes
  TrafficStats ts;    // and its counts
  const auto add = [&](const TrafficStats& x) {
    plan_s += x.seconds;
    ts.plans += x.plans, ts.searches += x.searches, ts.expansions += x.expansions, ts.agents += x.agents;
  };
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    if (sim.done()) {
      add(sim.state().traffic.stats());
      sim.reset(++seed);
      policy.reset();
    }
    sim.step(policy.act(sim));
    ++decisions;
  }
  add(sim.state().traffic.stats());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double sim_seconds = decisions * fx().s.episode.decision_interval;
  state.counters["sim_s/s"] = benchmark::Counter(sim_seconds, benchmark::Counter::kIsRate);
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(decisions * sim.substeps()), benchmark::Counter::kIsRate);
  state.counters["traffic_share"] = wall > 0 ? plan_s / wall : 0;  // layout A 3x6: 10 AGVs
  state.counters["plans/sim_s"] = sim_seconds > 0 ? static_cast<double>(ts.plans) / sim_seconds : 0;
  state.counters["searches/plan"] = ts.plans > 0 ? static_cast<double>(ts.searches) / static_cast<double>(ts.plans) : 0;
  state.counters["expansions/search"] =
      ts.searches > 0 ? static_cast<double>(ts.expansions) / static_cast<double>(ts.searches) : 0;
}
BENCHMARK(BM_SimulationGreedy)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// Traffic at saturated demand: layout A with 80 operations and no incidents,
// idle responders, one whole episode per iteration. Operations done per
// simulated minute, beside the same episodes with the AGVs as ghosts that
// never meet (the bound).
void traffic_throughput(benchmark::State& state, bool ghosts) {
  static const ModelPtr model = [] {
    Scenario s = fx().s;
    s.operations.count = 80;
    s.incidents.count = 0;
    return Model::make(std::move(s));
  }();
  Simulation sim(model);
  sim.set_ghost_agvs(ghosts);
  HeuristicPolicy idle(PolicyKind::idle);
  uint64_t seed = 0;
  double done = 0, minutes = 0, contacts = 0;
  for (auto _ : state) {
    sim.reset(++seed);
    while (!sim.done()) sim.step(idle.act(sim));
    done += sim.metrics().ops_done;
    contacts += sim.metrics().agv_contacts;
    minutes += sim.state().time / 60;
  }
  state.counters["ops/min"] = done / minutes;
  state.counters["contacts"] = contacts;
}
void BM_TrafficThroughput(benchmark::State& state) { traffic_throughput(state, false); }
void BM_TrafficGhosts(benchmark::State& state) { traffic_throughput(state, true); }
BENCHMARK(BM_TrafficThroughput)->Unit(benchmark::kMillisecond)->Iterations(4);
BENCHMARK(BM_TrafficGhosts)->Unit(benchmark::kMillisecond)->Iterations(4);

// The 150 x 100 m hall of 3,200 shelves (4 levels) of issue 15: 51,200
// stored goods must cost nothing while nothing falls. Idle responders, one
// episode per iteration: with the goods beside the same hall without
// them (300 s episodes, as the issue measured), and the hall at work (30 AGVs,
// 6 responders, 120 operations; 60 s episodes).
ModelPtr hall(int goods_per_level, int fleet, int responders, int operations, double duration) {
  Scenario s = parse_scenario(synthetic_warehouse_yaml(big_hall(goods_per_level, fleet, responders, operations)), "hall.yaml");
  s.episode.duration = duration;
  s.operations.release = {0, 0.8 * duration};
  return Model::make(std::move(s));
}

// One planning round of the whole fleet on the hall's lanes: N AGVs at
// distinct lane nodes bound for random shelves (the planner's worst case:
// every AGV replans at once). Time per AGV planned.
void BM_TrafficPlanHall(benchmark::State& state) {
  static const ModelPtr model = hall(0, 0, 1, 0, 60);
  const SimContext& c = model->context;
  const LaneGraph& lanes = c.L.lanes;
  const int n = static_cast<int>(state.range(0));
  Rng rng(5);
  std::vector<NodeId> free;
  for (size_t v = 0; v < lanes.g.nodes.size(); ++v)
    if (lanes.g.degree(NodeId(v)) > 0 && !c.traffic.keep_clear(NodeId(v))) free.push_back(NodeId(v));
  for (size_t k = free.size(); k > 1; --k) std::swap(free[k - 1], free[rng.uniform_int(0, int64_t(k) - 1)]);
  std::vector<TrafficAgent> agents(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    agents[i].at = free[static_cast<size_t>(i)];
    agents[i].goal = lanes.shelf_node[static_cast<size_t>(rng.uniform_int(0, int64_t(lanes.shelf_node.size()) - 1))];
    agents[i].rank = i;
  }
  TrafficPlanner planner;
  for (auto _ : state) planner.plan(c.traffic, agents);
  state.counters["ms/agent"] = benchmark::Counter(double(state.iterations()) * n / 1e3,
                                                  benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TrafficPlanHall)->Arg(10)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

// A shelf anomaly in the hall: at 1 s it throws a shelf's boxes toward its
// aisle. Physics steps per second over the 10 s after it (the boxes falling
// and settling), beside bare Bullet stepping the same bodies: the hall's
// shelves, the struck shelf's goods (wire makes them bodies once disturbed),
// and as many boxes thrown from its slots at 1.6 m/s toward its aisle.
struct HallAnomaly {
  ModelPtr model;
  uint64_t seed = 0;
  int shelf = -1, thrown = 0;
};
const HallAnomaly& hall_anomaly() {
  static const HallAnomaly a = [] {
    HallAnomaly h;
    Scenario s = hall(4, 0, 1, 0, 12)->scenario;
    s.incidents.count = 1;
    s.incidents.weights = {0, 1, 0};
    s.incidents.onset = {1, 1};
    h.model = Model::make(std::move(s));
    HeuristicPolicy idle(PolicyKind::idle);
    for (h.seed = 1; h.thrown == 0; ++h.seed) {  // the first episode whose anomaly has impact
      Simulation sim(h.model);
      sim.reset(h.seed);
      while (sim.state().time < 2) sim.step(idle.act(sim));
      h.thrown = static_cast<int>(sim.state().floor_cargo.size());
      for (const Incident& inc : sim.state().incidents)
        if (inc.type == IncidentType::shelf_anomaly) h.shelf = inc.shelf;
      if (h.thrown > 0) break;
    }
    return h;
  }();
  return a;
}

void BM_HallFallingCargo(benchmark::State& state) {
  const HallAnomaly& a = hall_anomaly();
  HeuristicPolicy idle(PolicyKind::idle);
  long steps = 0;
  double secs = 0;
  for (auto _ : state) {
    Simulation sim(a.model);
    sim.reset(a.seed);
    while (sim.state().time < 1) sim.step(idle.act(sim));
    const auto t0 = std::chrono::steady_clock::now();
    while (sim.state().time < 11) {
      sim.step(idle.act(sim));
      steps += sim.substeps();
    }
    secs += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.counters["steps/s"] = steps / secs;
  state.counters["thrown"] = a.thrown;
}
BENCHMARK(BM_HallFallingCargo)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_BareHallFallingCargo(benchmark::State& state) {
  const HallAnomaly& a = hall_anomaly();
  const SimContext& c = a.model->context;
  const Shelf& sh = a.model->scenario.shelves[size_t(a.shelf)];
  long steps = 0;
  double secs = 0;
  for (auto _ : state) {
    BareWorld w(a.model, false, false);
    const double yaw = deg_to_rad(sh.yaw);
    const size_t slots = c.cargo_slots[sh.shelf_type].size();
    // Toward the aisle of the shelf's primary access point, as wire throws them.
    const Vec2 to = c.L.gp.nodes[c.L.gp.shelf_node[size_t(a.shelf)]].pos - sh.pos;
    const Vec2 dir = (1.0 / std::max(1e-9, std::hypot(to.x, to.y))) * to;
    for (size_t k = 0; k < slots; ++k) {
      const Vec3 p = cargo_slot_position(c, a.shelf, static_cast<int>(k));
      const double mass = int(k) < a.thrown ? a.model->scenario.type_of(sh).good_mass : 0;  // the rest stay, static
      w.add_thrown_box(c.cargo_size[sh.shelf_type], mass, {p.x, p.y, p.z + 0.01}, yaw,
                       mass > 0 ? Vec3{1.6 * dir.x, 1.6 * dir.y, 0} : Vec3{0, 0, 0});
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < 600; ++i) w.step(i);
    secs += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    steps += 600;
  }
  state.counters["steps/s"] = steps / secs;
}
BENCHMARK(BM_BareHallFallingCargo)->Unit(benchmark::kMillisecond)->Iterations(2);

void hall_episodes(benchmark::State& state, const ModelPtr& model) {
  Simulation sim(model);
  HeuristicPolicy idle(PolicyKind::idle);
  uint64_t seed = 0;
  double seconds = 0, plans = 0, searches = 0, expansions = 0, failed = 0, failed_expansions = 0;
  for (auto _ : state) {
    sim.reset(++seed);
    while (!sim.done()) sim.step(idle.act(sim));
    seconds += sim.state().time;
    const TrafficStats& ts = sim.state().traffic.stats();
    plans += static_cast<double>(ts.plans);
    searches += static_cast<double>(ts.searches);
    expansions += static_cast<double>(ts.expansions);
    failed += static_cast<double>(ts.failed);
    failed_expansions += static_cast<double>(ts.failed_expansions);
  }
  state.counters["sim_s/s"] = benchmark::Counter(seconds, benchmark::Counter::kIsRate);
  state.counters["plans/sim_s"] = seconds > 0 ? plans / seconds : 0;
  state.counters["searches/plan"] = plans > 0 ? searches / plans : 0;
  state.counters["failed_share"] = searches > 0 ? failed / searches : 0;  // of the searches
  state.counters["failed_exp_share"] = expansions > 0 ? failed_expansions / expansions : 0;  // of the states expanded
  state.counters["bodies"] = static_cast<double>(sim.physics_for_testing().body_count());
  state.counters["stepped"] = static_cast<double>(sim.physics_for_testing().stepped_count());
}
void BM_HallStoredGoods(benchmark::State& state) {
  static const ModelPtr m = hall(4, 0, 1, 0, 300);
  hall_episodes(state, m);
}
void BM_HallNoGoods(benchmark::State& state) {
  static const ModelPtr m = hall(0, 0, 1, 0, 300);
  hall_episodes(state, m);
}
void BM_HallBusy(benchmark::State& state) {
  static const ModelPtr m = hall(4, 30, 6, 120, 60);
  hall_episodes(state, m);
}
BENCHMARK(BM_HallStoredGoods)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_HallNoGoods)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_HallBusy)->Unit(benchmark::kMillisecond)->Iterations(2);

long resident_kib() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, rss = 0;
  in >> pages >> rss;
  return rss * (sysconf(_SC_PAGESIZE) / 1024);
}

// Memory of one more episode instance (world, state, context) of layout A.
void BM_EpisodeMemory(benchmark::State& state) {
  fx();
  std::vector<std::unique_ptr<Simulation>> sims;
  const long before = resident_kib();
  for (auto _ : state) sims.push_back(std::make_unique<Simulation>(fx().model));
  const long after = resident_kib();
  state.counters["MiB/episode"] = (after - before) / 1024.0 / static_cast<double>(sims.size());
}
BENCHMARK(BM_EpisodeMemory)->Iterations(8)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
