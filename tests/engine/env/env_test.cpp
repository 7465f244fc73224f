// The environment: shapes and masks, rewards and costs against hand
// computation, and agreement with the simulation it wraps.
#include "engine/env/env.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/policy/policy.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

struct Buffers {
  std::vector<float> obs, rewards, costs;
  std::vector<uint8_t> masks, dones;
  explicit Buffers(const Env& e)
      : obs(e.n_agents() * e.obs_size()),
        rewards(e.n_agents()),
        costs(e.n_agents() * kCostKinds),
        masks(e.n_agents() * e.n_actions()),
        dones(e.n_agents()) {}
};

// Greedy responders expressed as the environment's discrete actions.
std::vector<int32_t> greedy_actions(const Env& env, HeuristicPolicy& p) {
  const std::vector<ResponderAction> a = p.act(env.sim());
  std::vector<int32_t> out(env.n_agents());
  for (int i = 0; i < env.n_agents(); ++i) out[i] = env.action_index(i, a[i]);
  return out;
}

TEST(Env, ShapesFollowTheConfig) {
  const Scenario s = load_scenario(test::repo_path("scenarios/layout-a-3x6.yaml"));
  const Layout L = derive_layout(s);
  EnvConfig cfg;
  cfg.grid = 9;
  cfg.max_moves = 5;
  cfg.max_incidents = 4;
  Env env(s, L, cfg);
  EXPECT_EQ(env.n_agents(), 3);
  EXPECT_EQ(env.n_actions(), 1 + 5 + 3);
  EXPECT_EQ(env.grid_size(), 9u * 9u * kGridChannels);
  EXPECT_EQ(env.vector_size(), 9u + 10u * 4u + env.n_actions());
  EXPECT_EQ(env.obs_size(), env.grid_size() + env.vector_size());
  EXPECT_EQ(env.state_size(), 3 * env.vector_size() + 6);
  Buffers b(env);
  env.reset(1, b.obs.data(), b.masks.data());
  for (int i = 0; i < env.n_agents(); ++i) {
    const uint8_t* m = b.masks.data() + i * env.n_actions();
    EXPECT_EQ(m[env.actions().stay], 1);
    int moves = 0;
    for (int k = 0; k < 5; ++k) moves += m[env.actions().move0 + k];
    EXPECT_GE(moves, 1) << "a responder at the depot can always move";
    EXPECT_EQ(m[env.actions().drop], 0) << "nothing to drop at the start";
    EXPECT_EQ(m[env.actions().respond], 0);
    // The mask is also the tail of the observation's vector part.
    const float* tail = b.obs.data() + (i + 1) * env.obs_size() - env.n_actions();
    for (int k = 0; k < env.n_actions(); ++k) EXPECT_EQ(tail[k], m[k]);
  }
  for (float v : b.obs) ASSERT_TRUE(std::isfinite(v));
  std::vector<float> state(env.state_size());
  env.state(state.data());
  for (float v : state) ASSERT_TRUE(std::isfinite(v));
}

TEST(Env, GridSeesWhatIsAround) {
  const Scenario s = load_scenario(test::repo_path("scenarios/layout-a-3x6.yaml"));
  const Layout L = derive_layout(s);
  Env env(s, L);
  Buffers b(env);
  env.reset(3, b.obs.data(), b.masks.data());
  const int n = env.config().grid;
  // The depot corner: the floor's edge is solid, the responder's own node is a node.
  const float* g = b.obs.data();
  float solid = 0, node = 0;
  for (int k = 0; k < n * n; ++k) {
    solid += g[kChSolid * n * n + k];
    node += g[kChNode * n * n + k];
  }
  EXPECT_GT(solid, n);   // at least the rows and columns beyond the walls
  EXPECT_GE(node, 1);
  EXPECT_EQ(g[kChNode * n * n + (n / 2) * n + n / 2], 1) << "the responder stands on a node";
}

TEST(Env, SafeDistanceCostIsTheMarginToEveryDeviceAndResponder) {
  const Scenario s = load_scenario(test::repo_path("scenarios/layout-a-3x6.yaml"));
  const Layout L = derive_layout(s);
  Env env(s, L);
  Buffers b(env);
  env.reset(5, b.obs.data(), b.masks.data());
  HeuristicPolicy greedy(PolicyKind::greedy);
  double seen = 0;
  for (int step = 0; step < 200 && !env.done(); ++step) {
    const auto a = greedy_actions(env, greedy);
    env.step(a.data(), b.obs.data(), b.masks.data(), b.rewards.data(), b.costs.data(), b.dones.data());
    const SimState& st = env.sim().state();
    const double d = s.responders.safe_distance;
    for (int i = 0; i < env.n_agents(); ++i) {
      double expected = 0;
      for (const Agv& agv : st.agvs) expected += std::max(0.0, d - distance(st.responders[i].pos, agv.pos));
      for (int j = 0; j < env.n_agents(); ++j)
        if (j != i) expected += std::max(0.0, d - distance(st.responders[i].pos, st.responders[j].pos));
      ASSERT_NEAR(b.costs[i * kCostKinds + kCostSafeDistance], expected, 1e-5) << "step " << step;
      seen += expected;
    }
  }
  EXPECT_GT(seen, 0) << "responders leaving the depot together are inside each other's d";
}

TEST(Env, HandlingAnIncidentEarnsRs) {
  // Only R_succ counts (beta = gamma = 0); one device failure sure to happen
  // and to be handled by greedy responders.
  const Scenario s = test::parse(test::minimal_scenario(
      "fleet: {count: 3}\noperations: {count: 6, release: [0, 2]}\n"
      "reward: {alpha: 1, beta: 0, gamma: 0, r_s: 10}\n"
      "incidents:\n  count: 1\n  types: {device_failure: 1}\n  onset: [12, 12]\n  response_time: 10\n"
      "  severity:\n    device_failure: {alpha: [0, -1, -5], beta: [[0,0,0],[2,0,0],[0,0,0]]}\n"));
  const Layout L = derive_layout(s);
  Env env(s, L);
  Buffers b(env);
  env.reset(2, b.obs.data(), b.masks.data());
  HeuristicPolicy greedy(PolicyKind::greedy);
  double total = 0;
  int paid = 0;
  while (!env.done()) {
    const auto a = greedy_actions(env, greedy);
    env.step(a.data(), b.obs.data(), b.masks.data(), b.rewards.data(), b.costs.data(), b.dones.data());
    for (int i = 1; i < env.n_agents(); ++i) EXPECT_EQ(b.rewards[i], b.rewards[0]);
    total += b.rewards[0];
    paid += b.rewards[0] != 0;
  }
  ASSERT_EQ(env.sim().state().incidents.front().state, IncidentState::resolved);
  EXPECT_DOUBLE_EQ(total, 10.0);
  EXPECT_EQ(paid, 1);
  for (uint8_t d : b.dones) EXPECT_EQ(d, 1);
}

TEST(Env, ALateOperationCostsRw) {
  // Deadlines no AGV can meet; only R_work counts.
  const Scenario s = test::parse(test::minimal_scenario(
      "operations: {count: 5, deadline_slack: [0.01, 0.01]}\nincidents: {count: 0}\n"
      "reward: {alpha: 0, beta: 1, gamma: 0, r_w: 2}\n"));
  const Layout L = derive_layout(s);
  Env env(s, L);
  Buffers b(env);
  env.reset(4, b.obs.data(), b.masks.data());
  std::vector<int32_t> stay(env.n_agents(), env.actions().stay);
  double total = 0;
  while (!env.done()) {
    env.step(stay.data(), b.obs.data(), b.masks.data(), b.rewards.data(), b.costs.data(), b.dones.data());
    total += b.rewards[0];
  }
  EXPECT_DOUBLE_EQ(total, -2.0 * 5);
  EXPECT_EQ(env.sim().metrics().deadline_violations, 5);
}

TEST(Env, GreedyThroughTheEnvIsTheSimulation) {
  const Scenario s = load_scenario(test::repo_path("scenarios/layout-b-2x4.yaml"));
  const Layout L = derive_layout(s);
  Simulation sim(s, L);
  sim.reset(11);
  HeuristicPolicy p1(PolicyKind::greedy), p2(PolicyKind::greedy);
  while (!sim.done()) sim.step(p1.act(sim));
  Env env(s, L);
  Buffers b(env);
  env.reset(11, b.obs.data(), b.masks.data());
  while (!env.done()) {
    const auto a = greedy_actions(env, p2);
    env.step(a.data(), b.obs.data(), b.masks.data(), b.rewards.data(), b.costs.data(), b.dones.data());
  }
  EXPECT_EQ(metric_list(env.sim().metrics()), metric_list(sim.metrics()));
}

TEST(Env, RelaxedActionsTakeTheBestAllowedChoice) {
  const Scenario s = load_scenario(test::repo_path("scenarios/layout-a-2x4.yaml"));
  const Layout L = derive_layout(s);
  Env a(s, L), b(s, L);
  Buffers ba(a), bb(b);
  a.reset(7, ba.obs.data(), ba.masks.data());
  b.reset(7, bb.obs.data(), bb.masks.data());
  for (int step = 0; step < 30; ++step) {
    std::vector<float> probs(a.n_agents() * a.n_actions(), 0.0f);
    std::vector<int32_t> pick(a.n_agents());
    for (int i = 0; i < a.n_agents(); ++i) {
      // Most weight on a disallowed action, then on the first move.
      probs[i * a.n_actions() + a.actions().drop] = 0.9f;
      probs[i * a.n_actions() + a.actions().move0] = 0.1f;
      pick[i] = ba.masks[i * a.n_actions() + a.actions().drop] ? a.actions().drop : a.actions().move0;
    }
    a.step_relaxed(probs.data(), ba.obs.data(), ba.masks.data(), ba.rewards.data(), ba.costs.data(), ba.dones.data());
    b.step(pick.data(), bb.obs.data(), bb.masks.data(), bb.rewards.data(), bb.costs.data(), bb.dones.data());
    ASSERT_EQ(ba.obs, bb.obs) << "step " << step;
  }
}

TEST(Env, GraphSnapshotAndConstraintMatrix) {
  const Scenario s = load_scenario(test::repo_path("scenarios/layout-a-3x6.yaml"));
  const Layout L = derive_layout(s);
  Env env(s, L);
  Buffers b(env);
  env.reset(5, b.obs.data(), b.masks.data());
  std::vector<float> nodes(env.node_count() * kNodeFeatures);
  env.graph_snapshot(nodes.data());
  double w = 0;
  for (size_t k = 0; k < env.node_count(); ++k) w += nodes[k * kNodeFeatures + 0];
  EXPECT_GT(w, 0);
  std::vector<uint8_t> mc(env.n_agents() * env.config().grid * env.config().grid);
  env.constraint_matrix(mc.data());
  for (uint8_t v : mc) EXPECT_LE(v, 1);
  EXPECT_DOUBLE_EQ(env.constraint_threshold(), std::floor(0.05 * 300));
}

}  // namespace
}  // namespace wire::engine
