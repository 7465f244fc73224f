// Whole episodes: operations without incidents, baselines against idle,
// determinism, and a physics blow-up ending an episode cleanly.
#include "engine/base/rng.hpp"
#include "engine/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>

#include "engine/layout/graph_io.hpp"
#include "engine/policy/policy.hpp"
#include "engine/scenario/synthetic_layout.hpp"
#include "engine/sim/cargo.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

EpisodeMetrics run_episode(const Scenario& s, const Layout& L, PolicyKind kind, uint64_t seed) {
  Simulation sim(Model::make(s, L));
  sim.reset(seed);
  HeuristicPolicy p(kind);
  while (!sim.done()) sim.step(p.act(sim));
  return sim.metrics();
}

std::string without_incidents(const std::string& file, int ops, double duration) {
  std::ifstream in(test::repo_path("scenarios/" + file));
  std::string t((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto set = [&](const std::string& block, const std::string& key, const std::string& value) {
    const size_t b = t.find("\n" + block + ":");
    const size_t k = t.find("  " + key + ":", b);
    const size_t e = t.find('\n', k);
    t.replace(k, e - k, "  " + key + ": " + value);
  };
  set("incidents", "count", "0");
  set("operations", "count", std::to_string(ops));
  set("episode", "duration", std::to_string(duration));
  return t;
}

TEST(Simulation, AgvsNeverTouchABurntAgv) {
  // Equipment fires only, nobody responding: every burnt AGV stands where it
  // stopped while the others drive round it.
  for (const char* file : {"layout-a-4x8.yaml", "layout-b-2x4.yaml"}) {
    std::string text = test::slurp(test::repo_path(std::string("scenarios/") + file));
    const std::string mix = "types: {device_failure: 1, shelf_anomaly: 1, fire: 1}";
    ASSERT_NE(text.find(mix), std::string::npos);
    text.replace(text.find(mix), mix.size(), "types: {fire: 1}");
    const ModelPtr model = Model::make(test::parse(text, test::repo_path(std::string("scenarios/") + file)));
    for (int e = 0; e < 3; ++e) {
      const uint64_t seed = episode_seed(42, 0, e);  // wire simulate's first episodes
      Simulation sim(model);
      sim.reset(seed);
      while (!sim.done()) sim.step({});
      EXPECT_GT(sim.metrics().incidents, 0) << file;
      EXPECT_EQ(sim.metrics().agv_contacts, 0) << file << " seed " << seed;
    }
  }
}

TEST(Simulation, WithoutIncidentsEveryTaskFinishesAndAgvsNeverTouch) {
  for (const char* file : {"layout-a-3x6.yaml", "layout-b-3x6.yaml", "layout-c-3x6.yaml"}) {
    const Scenario s = test::parse(without_incidents(file, 20, 900), test::repo_path(std::string("scenarios/") + file));
    const Layout L = derive_layout(s);
    for (uint64_t seed : {1, 2, 3}) {
      Simulation sim(Model::make(s, L));
      sim.reset(seed);
      HeuristicPolicy p(PolicyKind::idle);
      while (!sim.done()) sim.step(p.act(sim));
      const EpisodeMetrics m = sim.metrics();
      std::string stuck;  // where the AGVs with work were at the end
      for (size_t i = 0; i < sim.state().agvs.size(); ++i) {
        const Agv& a = sim.state().agvs[i];
        if (!a.task.valid()) continue;
        stuck += " agv " + std::to_string(i) + " " + to_string(a.mode) + " at " + std::to_string(a.place.from.value()) + "->" +
                 std::to_string(a.place.to.value()) + " goal " + std::to_string(a.goal.value()) + " stood " + std::to_string(a.stood) + ";";
      }
      EXPECT_EQ(m.ops_done, 20) << file << " seed " << seed << ":" << stuck;
      EXPECT_EQ(m.agv_contacts, 0) << file << " seed " << seed;
      // Nor shelves and obstacles (layout B's lanes along its racks' north
      // ends once passed 8 cm too close: issue 15, defect 3).
      EXPECT_EQ(m.agv_static_contacts, 0) << file << " seed " << seed;
      EXPECT_EQ(m.blew_up, 0);
    }
  }
}

// agv_longest_stand against what an observer sees: the longest run of
// decision steps over which an AGV with work, not handling, kept its place.
// The jam hall's first episode of seed 42 (wire simulate's) holds a wait of
// over a minute for a station.
TEST(Simulation, LongestStandIsTheLongestAnAgvWithWorkStoodStill) {
  const Scenario s = load_scenario(test::repo_path("scenarios/examples/jam-hall.yaml"));
  Simulation sim(Model::make(s));
  sim.reset(episode_seed(42, 0, 0));
  HeuristicPolicy p(PolicyKind::idle);
  std::vector<Vec2> last(sim.state().agvs.size());
  std::vector<double> since(sim.state().agvs.size(), -1);
  double longest = 0;
  while (!sim.done()) {
    sim.step(p.act(sim));
    for (size_t i = 0; i < last.size(); ++i) {
      const Agv& a = sim.state().agvs[i];
      const bool standing = a.task.valid() && a.dwell <= 0 && distance(a.pos, last[i]) < 1e-9;
      if (!standing) since[i] = -1;
      else if (since[i] < 0) since[i] = sim.state().time - s.episode.decision_interval;
      if (since[i] >= 0) longest = std::max(longest, sim.state().time - since[i]);
      last[i] = a.pos;
    }
  }
  const double reported = sim.metrics().agv_longest_stand;
  EXPECT_GT(longest, 30.0) << "no long stand to measure";
  // Each end within a step: seen at decisions, a stand's start is known to a
  // step (since: the step before it was first seen) and its end to a step.
  EXPECT_NEAR(reported, longest, 2 * s.episode.decision_interval + 1e-6) << "observed " << longest;
}

// The jam hall (scenarios/examples/jam-hall.yaml): before the traffic
// planner's rescue its episodes 1 and 5 of seed 42 stood for good, an AGV
// with work waiting 525 s and 432 s, with 40 and 46 operations done of 133.
// Now what an AGV waits longest is its turn at a station (65-91 s).
TEST(Simulation, TheJamHallDoesNotJam) {
  const Scenario s = load_scenario(test::repo_path("scenarios/examples/jam-hall.yaml"));
  const Layout L = derive_layout(s);
  for (int e : {1, 5}) {
    const EpisodeMetrics m = run_episode(s, L, PolicyKind::idle, episode_seed(42, 0, e));
    EXPECT_LT(m.agv_longest_stand, 150.0) << "episode " << e;
    EXPECT_GE(m.ops_done, 60) << "episode " << e;
    EXPECT_EQ(m.agv_contacts, 0) << "episode " << e;
    EXPECT_EQ(m.agv_static_contacts, 0) << "episode " << e;
  }
}

// The 3,200-shelf hall of `engine.hall_30_agvs_real_time` (30 AGVs, 6
// responders) with 900 operations over 3,600 s. Its episode 0 of seed 101
// stood for good from t = 1,400 s: a chain pushed by priority inheritance
// (A pushes B pushes C pushes D) had D planned through a place touching A's,
// which A could not leave before the chain moved. 115 operations were done by
// t = 1,200 s and 30 more in the next 600 s, and the AGV being rescued stood
// to the end (873 s at t = 1,800 s); now 81 more, and at t = 1,200, 1,500
// and 1,800 s no AGV with work had stood more than 12 s. Run to t = 1,800 s
// (6 s here).
TEST(Simulation, TheBigHallDoesNotJam) {
  Scenario s = parse_scenario(synthetic_warehouse_yaml(big_hall(4, 30, 6, 900)), "hall.yaml");
  s.operations.release = {0, 2880};
  s.episode.duration = 3600;
  Simulation sim(Model::make(std::move(s)));
  sim.reset(episode_seed(101, 0, 0));
  HeuristicPolicy idle(PolicyKind::idle);
  int done_at_1200 = -1;
  while (sim.state().time < 1800) {
    sim.step(idle.act(sim));
    if (done_at_1200 < 0 && sim.state().time >= 1200) done_at_1200 = sim.metrics().ops_done;
  }
  EXPECT_GE(sim.metrics().ops_done - done_at_1200, 50) << "done by t = 1,200 s: " << done_at_1200;
  double longest = 0;
  for (const Agv& a : sim.state().agvs)
    if (a.task.valid()) longest = std::max(longest, a.stood);
  EXPECT_LT(longest, 200.0);
  EXPECT_EQ(sim.metrics().agv_contacts, 0);
  EXPECT_EQ(sim.metrics().agv_static_contacts, 0);
}

// A station has at most 2 x 4 operations under way (operations.cpp,
// kStationWork): layout A with 20 AGVs and 80 outbound operations released
// at once, 40 for each of its two outbound stations.
TEST(Simulation, AStationHasAtMostEightOperationsUnderWay) {
  Scenario s = load_scenario(test::repo_path("scenarios/layout-a-3x6.yaml"));
  s.fleet.count = 20;
  s.operations.count = 80;
  s.operations.inbound_share = 0;
  s.operations.release = {0, 1};
  s.incidents.count = 0;
  Simulation sim(Model::make(std::move(s)));
  sim.reset(episode_seed(42, 0, 0));
  HeuristicPolicy idle(PolicyKind::idle);
  int most = 0;
  while (!sim.done()) {
    sim.step(idle.act(sim));
    std::map<int, int> under_way;
    for (const Task& t : sim.state().tasks)
      if (t.status == TaskStatus::in_progress) most = std::max(most, ++under_way[t.station]);
  }
  EXPECT_EQ(most, 8);
  EXPECT_GT(sim.metrics().ops_done, 20);
}

// The count of AGV-solid overlaps counts: an AGV stopped inside a shelf
// (failed, so it stays there) is one every physics step, whether or not it
// moved since the last (count_distances tests a standing AGV once), and one
// out in an aisle is none.
TEST(Simulation, AnAgvInsideAShelfIsCountedEveryStep) {
  Simulation sim(Model::make(load_scenario(test::repo_path("scenarios/layout-a-3x6.yaml"))));
  sim.reset(7);
  const std::vector<Vec2>& hull = sim.context().L.solids.front().hull.points;
  Vec2 inside{0, 0};
  for (const Vec2& p : hull) inside = inside + (1.0 / static_cast<double>(hull.size())) * p;
  Agv& a = sim.state_for_testing().agvs.front();
  a.failed = true;
  a.pos = inside;
  HeuristicPolicy idle(PolicyKind::idle);
  for (int k = 0; k < 3; ++k) sim.step(idle.act(sim));
  EXPECT_EQ(sim.metrics().agv_static_contacts, 3 * sim.substeps());
  a.pos = inside + Vec2{0.01, 0};  // moved: tested again
  sim.step(idle.act(sim));
  EXPECT_EQ(sim.metrics().agv_static_contacts, 4 * sim.substeps());
  a.pos = sim.context().L.lanes.g.nodes[a.home].pos;  // back where it parks
  sim.step(idle.act(sim));
  EXPECT_EQ(sim.metrics().agv_static_contacts, 4 * sim.substeps());
}

TEST(Simulation, RespondersAtWorkNeverTouchAnAgv) {
  for (const char* file : {"layout-a-3x6.yaml", "layout-b-3x6.yaml", "layout-c-2x4.yaml"}) {
    const Scenario s = load_scenario(test::repo_path(std::string("scenarios/") + file));
    const Layout L = derive_layout(s);
    for (PolicyKind kind : {PolicyKind::greedy, PolicyKind::assign}) {
      double resolved = 0;
      for (int e = 0; e < 2; ++e) {
        const uint64_t seed = episode_seed(42, 0, e);  // wire simulate's first episodes
        const EpisodeMetrics m = run_episode(s, L, kind, seed);
        EXPECT_EQ(m.responder_contacts, 0) << file << " " << to_string(kind) << " seed " << seed;
        EXPECT_EQ(m.agv_contacts, 0) << file << " " << to_string(kind) << " seed " << seed;
        resolved += m.incidents_resolved;
      }
      EXPECT_GT(resolved, 0) << file << " " << to_string(kind) << ": the responders got nowhere";
    }
  }
}

TEST(Simulation, SameSeedSameEpisode) {
  const Scenario s = load_scenario(test::repo_path("scenarios/layout-a-3x6.yaml"));
  const Layout L = derive_layout(s);
  const auto a = metric_list(run_episode(s, L, PolicyKind::greedy, 7));
  const auto b = metric_list(run_episode(s, L, PolicyKind::greedy, 7));
  const auto c = metric_list(run_episode(s, L, PolicyKind::greedy, 8));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // Reset on one simulation object gives the same as a fresh one.
  Simulation sim(Model::make(s, L));
  HeuristicPolicy p(PolicyKind::greedy);
  for (int round = 0; round < 2; ++round) {
    sim.reset(7);
    p.reset();
    while (!sim.done()) sim.step(p.act(sim));
    EXPECT_EQ(metric_list(sim.metrics()), a) << "round " << round;
  }
}

TEST(Simulation, GoldenHashOfAWholeEpisode) {
  // Every decision's state of a fixed episode, bit for bit: positions, fire
  // field, incidents; then the metrics.
  const Scenario s = load_scenario(test::repo_path("scenarios/layout-a-2x4.yaml"));
  const Layout L = derive_layout(s);
  Simulation sim(Model::make(s, L));
  sim.reset(11);
  HeuristicPolicy p(PolicyKind::greedy);
  p.reset();
  test::Hasher h;
  while (!sim.done()) {
    sim.step(p.act(sim));
    const SimState& st = sim.state();
    h.add(st.time);
    for (const Agv& a : st.agvs) h.add(a.pos), h.add(a.yaw);
    for (const Responder& r : st.responders) h.add(r.pos), h.add(r.yaw), h.add(r.extinguishant), h.add(r.carrying);
    for (const Incident& i : st.incidents) h.add(i.state), h.add(i.node), h.add(i.work);
    h.add_all(st.fire.temperature);
    h.add_all(st.fire.fuel);
  }
  for (const auto& [name, m] : metric_list(sim.metrics())) h.add(m);
  test::expect_golden_hash("simulation.layout-a-2x4.greedy.seed11", h.value());
}

TEST(Simulation, BaselinesBeatIdleByAWideMargin) {
  for (const char* file : {"layout-a-3x6.yaml", "layout-b-3x6.yaml", "layout-c-3x6.yaml"}) {
    const Scenario s = load_scenario(test::repo_path(std::string("scenarios/") + file));
    const Layout L = derive_layout(s);
    const int episodes = 8;
    double sf[3] = {0, 0, 0}, f[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int e = 0; e < episodes; ++e) {
        const EpisodeMetrics m = run_episode(s, L, static_cast<PolicyKind>(k), 100 + e);
        sf[k] += m.rate_sf / episodes;
        f[k] += m.rate_f / episodes;
      }
    for (int k : {1, 2}) {
      EXPECT_GT(sf[k], sf[0] + 0.3) << file << " " << to_string(static_cast<PolicyKind>(k)) << " rate_sf";
      EXPECT_LT(f[k], 0.7 * f[0]) << file << " " << to_string(static_cast<PolicyKind>(k)) << " rate_f";
    }
  }
}

TEST(Simulation, AFiniteEpisodeLength) {
  const Scenario s = test::parse(test::minimal_scenario("episode: {duration: 10, decision_interval: 0.5, physics_rate: 100}\n"));
  const Layout L = derive_layout(s);
  Simulation sim(Model::make(s, L));
  EXPECT_EQ(sim.substeps(), 50);
  int steps = 0;
  while (!sim.done()) {
    sim.step({});
    ++steps;
  }
  EXPECT_EQ(steps, 20);
  EXPECT_NEAR(sim.state().time, 10.0, 1e-9);
}

TEST(Simulation, NonFinitePhysicsEndsTheEpisodeWithAReport) {
  const Scenario s = test::parse(test::minimal_scenario());
  const Layout L = derive_layout(s);
  Simulation sim(Model::make(s, L));
  sim.step({});
  // Throw a good off its shelf with a NaN velocity.
  materialise_shelf(sim.context(), sim.state_for_testing(), sim.physics_for_testing(), 0);
  const BodyId b = sim.state().shelf_cargo[0].front().body;
  sim.physics_for_testing().set_velocity(b, {std::nan(""), 0, 0}, {0, 0, 0});
  for (int i = 0; i < 5 && !sim.done(); ++i) sim.step({});
  EXPECT_TRUE(sim.done());
  EXPECT_TRUE(sim.state().blew_up);
  EXPECT_NE(sim.state().blow_up_message.find("body " + std::to_string(b.value())), std::string::npos)
      << sim.state().blow_up_message;
  EXPECT_NE(sim.state().blow_up_message.find("step "), std::string::npos);
  EXPECT_EQ(sim.metrics().blew_up, 1);
}

TEST(Simulation, MetricsFollowThePapersFormulas) {
  const Scenario s = load_scenario(test::repo_path("scenarios/layout-a-2x4.yaml"));
  const Layout L = derive_layout(s);
  Simulation sim(Model::make(s, L));
  HeuristicPolicy p(PolicyKind::greedy);
  while (!sim.done()) sim.step(p.act(sim));
  const SimState& st = sim.state();
  const EpisodeMetrics m = sim.metrics();
  int done = 0;
  for (const Task& t : st.tasks) done += t.status == TaskStatus::done || t.status == TaskStatus::late_done;
  EXPECT_DOUBLE_EQ(m.rate_s, static_cast<double>(done) / st.tasks.size());
  // V^f at the end (Defs. 4, 8): the nodes with an incident not handled.
  std::set<NodeId> vf;
  int unresolved = 0;
  for (const Incident& inc : st.incidents)
    if (inc.state == IncidentState::failed || inc.state == IncidentState::open) {
      vf.insert(inc.node);
      ++unresolved;
    }
  EXPECT_DOUBLE_EQ(m.rate_f, static_cast<double>(vf.size()) / L.gp.nodes.size());
  EXPECT_DOUBLE_EQ(m.rate_unresolved, m.incidents > 0 ? unresolved / m.incidents : 0.0);
  EXPECT_GE(m.rate_sf, 0.0);
  EXPECT_LE(m.rate_sf, 1.0);
  EXPECT_EQ(m.incidents, m.incidents_resolved + m.incidents_failed);
}

}  // namespace
}  // namespace wire::engine
