// The environment: shapes and masks, rewards and costs against hand
// computation, and agreement with the simulation it wraps.
#include "engine/env/env.hpp"

#include <thread>

#include <gtest/gtest.h>

#include <cmath>

#include "engine/env/env_buffers.hpp"
#include "engine/env/incident_log.hpp"
#include "engine/policy/policy.hpp"
#include "engine/sim/incidents.hpp"
#include "engine/sim/motion.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

ModelPtr load_model(const std::string& file) { return Model::load(test::repo_path("scenarios/" + file)); }

// Greedy responders expressed as the environment's discrete actions.
std::vector<int32_t> greedy_actions(const Env& env, HeuristicPolicy& p) {
  const std::vector<ResponderAction> a = p.act(env.sim());
  std::vector<int32_t> out(env.n_agents());
  for (int i = 0; i < env.n_agents(); ++i) out[i] = env.action_index(i, a[i]);
  return out;
}

TEST(Env, ShapesFollowTheConfig) {
  EnvConfig cfg;
  cfg.grid = 9;
  cfg.max_moves = 5;
  cfg.max_incidents = 4;
  Env env(load_model("layout-a-3x6.yaml"), cfg);
  EXPECT_EQ(env.n_agents(), 3);
  EXPECT_EQ(env.n_actions(), 1 + 5 + 3);
  EXPECT_EQ(env.grid_size(), 9u * 9u * kGridChannels);
  EXPECT_EQ(env.vector_size(), 9u + 10u * 4u + (8u + 4u) * 5u + env.n_actions());
  EXPECT_EQ(env.state_size(), 3 * env.vector_size() + 6);
  EnvStorage b(env.shapes());
  env.reset(1, b.obs());
  for (int i = 0; i < env.n_agents(); ++i) {
    const uint8_t* m = b.mask.data() + i * env.n_actions();
    EXPECT_EQ(m[env.actions().stay], 1);
    int moves = 0;
    for (int k = 0; k < 5; ++k) moves += m[env.actions().move0 + k];
    EXPECT_GE(moves, 1) << "a responder at the depot can always move";
    EXPECT_EQ(m[env.actions().drop], 0) << "nothing to drop at the start";
    EXPECT_EQ(m[env.actions().respond], 0);
    // The mask is also the tail of the observation's vector part.
    const float* tail = b.vector.data() + (i + 1) * env.vector_size() - env.n_actions();
    for (int k = 0; k < env.n_actions(); ++k) EXPECT_EQ(tail[k], m[k]);
  }
  for (float v : b.grid) ASSERT_TRUE(std::isfinite(v));
  for (float v : b.vector) ASSERT_TRUE(std::isfinite(v));
  std::vector<float> state(env.state_size());
  env.state(state);
  for (float v : state) ASSERT_TRUE(std::isfinite(v));
}

TEST(Env, GridSeesWhatIsAround) {
  Env env(load_model("layout-a-3x6.yaml"));
  EnvStorage b(env.shapes());
  env.reset(3, b.obs());
  const int n = env.config().grid;
  // The depot corner: the floor's edge is solid, the responder's own node is a node.
  const float* g = b.grid.data();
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
  Env env(load_model("layout-a-3x6.yaml"));
  const Scenario& s = env.model()->scenario;
  EnvStorage b(env.shapes());
  env.reset(5, b.obs());
  HeuristicPolicy greedy(PolicyKind::greedy);
  double seen = 0;
  for (int step = 0; step < 200 && !env.done(); ++step) {
    const auto a = greedy_actions(env, greedy);
    env.step(a, b.obs(), b.out());
    const SimState& st = env.sim().state();
    const double d = s.responders.safe_distance;
    for (int i = 0; i < env.n_agents(); ++i) {
      double expected = 0;
      for (const Agv& agv : st.agvs) expected += std::max(0.0, d - distance(st.responders[i].pos, agv.pos));
      for (int j = 0; j < env.n_agents(); ++j)
        if (j != i) expected += std::max(0.0, d - distance(st.responders[i].pos, st.responders[j].pos));
      ASSERT_NEAR(b.cost[i * kCostKinds + kCostSafeDistance], expected, 1e-5) << "step " << step;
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
  Env env(Model::make(s));
  EnvStorage b(env.shapes());
  env.reset(2, b.obs());
  HeuristicPolicy greedy(PolicyKind::greedy);
  double total = 0;
  int paid = 0;
  StepInfo info;
  while (!env.done()) {
    const auto a = greedy_actions(env, greedy);
    info = env.step(a, b.obs(), b.out());
    for (int i = 1; i < env.n_agents(); ++i) EXPECT_EQ(b.reward[i], b.reward[0]);
    total += b.reward[0];
    paid += b.reward[0] != 0;
  }
  ASSERT_EQ(env.sim().state().incidents.front().state, IncidentState::resolved);
  EXPECT_DOUBLE_EQ(total, 10.0);
  EXPECT_EQ(paid, 1);
  EXPECT_TRUE(info.done());
}

TEST(Env, AFailedIncidentStaysInViewUntilItsHazardIsGone) {
  // A device failure nobody repairs: open (present 1) until its 120 s are up,
  // then failed with the AGV still stopped (present 0.5), paid -r_s once.
  const Scenario s = test::parse(test::minimal_scenario(
      "fleet: {count: 2}\noperations: {count: 0}\n"
      "reward: {alpha: 1, beta: 0, gamma: 0, r_s: 10}\n"
      "incidents:\n  count: 1\n  types: {device_failure: 1}\n  onset: [5, 5]\n"
      "  severity:\n    device_failure: {alpha: [-5, 5, 5]}\n"
      "episode: {duration: 200}\n"));
  Env env(Model::make(s));
  EnvStorage b(env.shapes());
  env.reset(1, b.obs());
  const size_t first_incident = 9;  // after the agent's own features
  double total = 0;
  std::vector<float> seen;
  while (!env.done()) {
    env.step(std::vector<int32_t>(env.n_agents(), 0), b.obs(), b.out());
    total += b.reward[0];
    seen.push_back(b.vector[first_incident]);
  }
  EXPECT_EQ(env.sim().state().incidents.front().state, IncidentState::failed);
  EXPECT_DOUBLE_EQ(total, -10.0);
  EXPECT_EQ(seen[10], 1.0f) << "open";
  EXPECT_EQ(seen[150], 0.5f) << "failed, the AGV still stopped";
  EXPECT_EQ(seen.back(), 0.5f);
}

TEST(Env, ALateOperationCostsRw) {
  // Deadlines no AGV can meet; only R_work counts.
  const Scenario s = test::parse(test::minimal_scenario(
      "operations: {count: 5, deadline_slack: [0.01, 0.01]}\nincidents: {count: 0}\n"
      "reward: {alpha: 0, beta: 1, gamma: 0, r_w: 2}\n"));
  Env env(Model::make(s));
  EnvStorage b(env.shapes());
  env.reset(4, b.obs());
  std::vector<int32_t> stay(env.n_agents(), env.actions().stay);
  double total = 0;
  while (!env.done()) {
    env.step(stay, b.obs(), b.out());
    total += b.reward[0];
  }
  EXPECT_DOUBLE_EQ(total, -2.0 * 5);
  EXPECT_EQ(env.sim().metrics().deadline_violations, 5);
}

TEST(Env, GreedyThroughTheEnvIsTheSimulation) {
  const ModelPtr model = load_model("layout-b-2x4.yaml");
  Simulation sim(model);
  sim.reset(11);
  HeuristicPolicy p1(PolicyKind::greedy), p2(PolicyKind::greedy);
  while (!sim.done()) sim.step(p1.act(sim));
  Env env(model);
  EnvStorage b(env.shapes());
  env.reset(11, b.obs());
  while (!env.done()) {
    const auto a = greedy_actions(env, p2);
    env.step(a, b.obs(), b.out());
  }
  EXPECT_EQ(metric_list(env.sim().metrics()), metric_list(sim.metrics()));
}

TEST(Env, RelaxedActionsTakeTheBestAllowedChoice) {
  const ModelPtr model = load_model("layout-a-2x4.yaml");
  Env a(model), b(model);
  EnvStorage ba(a.shapes()), bb(b.shapes());
  a.reset(7, ba.obs());
  b.reset(7, bb.obs());
  for (int step = 0; step < 30; ++step) {
    std::vector<float> probs(a.n_agents() * a.n_actions(), 0.0f);
    std::vector<int32_t> pick(a.n_agents());
    for (int i = 0; i < a.n_agents(); ++i) {
      // Most weight on a disallowed action, then on the first move.
      probs[i * a.n_actions() + a.actions().drop] = 0.9f;
      probs[i * a.n_actions() + a.actions().move0] = 0.1f;
      pick[i] = ba.mask[i * a.n_actions() + a.actions().drop] ? a.actions().drop : a.actions().move0;
    }
    a.step_relaxed(probs, ba.obs(), ba.out());
    b.step(pick, bb.obs(), bb.out());
    ASSERT_EQ(ba.grid, bb.grid) << "step " << step;
    ASSERT_EQ(ba.vector, bb.vector) << "step " << step;
  }
}

TEST(Env, GraphSnapshotAndConstraintMatrix) {
  Env env(load_model("layout-a-3x6.yaml"));
  EnvStorage b(env.shapes());
  env.reset(5, b.obs());
  std::vector<float> nodes(env.node_count() * kNodeFeatures);
  env.graph_snapshot(nodes);
  double w = 0;
  for (size_t k = 0; k < env.node_count(); ++k) w += nodes[k * kNodeFeatures + 0];
  EXPECT_GT(w, 0);
  std::vector<uint8_t> mc(env.n_agents() * env.config().grid * env.config().grid);
  env.constraint_matrix(mc);
  for (uint8_t v : mc) EXPECT_LE(v, 1);
  EXPECT_DOUBLE_EQ(env.constraint_threshold(), std::floor(0.05 * 300));
}

TEST(Env, AWronglySizedBufferIsAnErrorNotAnOverflow) {
  Env env(load_model("layout-a-2x4.yaml"));
  EnvStorage b(env.shapes());
  env.reset(1, b.obs());
  std::vector<float> short_grid(b.grid.size() - 1);
  try {
    env.reset(1, {short_grid, b.vector, b.mask});
    FAIL() << "a short grid buffer was accepted";
  } catch (const ShapeError& e) {
    EXPECT_NE(std::string(e.what()).find("grid has " + std::to_string(short_grid.size())), std::string::npos) << e.what();
  }
  std::vector<int32_t> three(env.n_agents() + 1, 0);
  EXPECT_THROW(env.step(three, b.obs(), b.out()), ShapeError);
  std::vector<float> costs(1);
  EXPECT_THROW(env.step(b.actions, b.obs(), {b.reward, costs}), ShapeError);
  std::vector<int32_t> bad(env.n_agents(), env.n_actions());
  EXPECT_THROW(env.step(bad, b.obs(), b.out()), ShapeError) << "an action index past the last";
  std::vector<float> state(env.state_size() + 3);
  EXPECT_THROW(env.state(state), ShapeError);
  std::vector<uint8_t> mc(3);
  EXPECT_THROW(env.constraint_matrix(mc), ShapeError);
  // Nothing moved: the env still steps.
  EXPECT_EQ(env.sim().state().time, 0);
  env.step(b.actions, b.obs(), b.out());
  EXPECT_GT(env.sim().state().time, 0);
}

TEST(Env, TheTimeLimitIsATruncationNotATermination) {
  const Scenario s = test::parse(test::minimal_scenario("episode: {duration: 5, decision_interval: 1}\n"));
  Env env(Model::make(s));
  EnvStorage b(env.shapes());
  env.reset(1, b.obs());
  std::vector<StepInfo> infos;
  while (!env.done()) infos.push_back(env.step(b.actions, b.obs(), b.out()));
  ASSERT_EQ(infos.size(), 5u);
  for (size_t k = 0; k + 1 < infos.size(); ++k) {
    EXPECT_FALSE(infos[k].truncated) << k;
    EXPECT_FALSE(infos[k].terminated) << k;
  }
  EXPECT_TRUE(infos.back().truncated);
  EXPECT_FALSE(infos.back().terminated);
  EXPECT_DOUBLE_EQ(infos.back().time, 5.0);
}

TEST(Env, AnInvalidConfigIsRefused) {
  const ModelPtr model = load_model("layout-a-2x4.yaml");
  const auto refused = [&](EnvConfig c, const std::string& key) {
    const InputError e = test::expect_input_error([&] { Env env(model, c); });
    EXPECT_EQ(e.key(), key) << e.what();
  };
  EnvConfig c;
  c.cell = 0;  // divided by everywhere
  refused(c, "env.cell");
  c = {};
  c.grid = 10;  // no centre cell
  refused(c, "env.grid");
  c = {};
  c.max_moves = 0;
  refused(c, "env.max_moves");
  c = {};
  c.unsafe_budget = -0.1;
  refused(c, "env.unsafe_budget");
}

TEST(Env, AnInvalidConfigInYamlIsALocatedError) {
  const std::string text = test::minimal_scenario("env:\n  grid: 10\n");
  const InputError e = test::expect_input_error([&] { test::parse(text); });
  EXPECT_EQ(e.key(), "env.grid");
  EXPECT_EQ(e.loc().line, test::line_of(text, "grid: 10"));
  EXPECT_GT(e.loc().column, 0);
  EXPECT_NE(std::string(e.what()).find("odd"), std::string::npos) << e.what();
  const InputError zero = test::expect_input_error([&] { test::parse(test::minimal_scenario("env:\n  cell: 0\n")); });
  EXPECT_EQ(zero.key(), "env.cell");
  const InputError unknown = test::expect_input_error([&] { test::parse(test::minimal_scenario("env:\n  grids: 9\n")); });
  EXPECT_NE(std::string(unknown.what()).find("grids"), std::string::npos) << unknown.what();
  // And a good one shapes the env.
  const Scenario s = test::parse(test::minimal_scenario("env:\n  grid: 7\n  max_moves: 4\n"));
  Env env(Model::make(s));
  EXPECT_EQ(env.config().grid, 7);
  EXPECT_EQ(env.n_actions(), 1 + 4 + 3);
}

TEST(Env, OneActionMappingBothWays) {
  ActionLayout act(4);
  ActionOptions o;
  o.moves = {NodeId(10), NodeId(11)};
  o.respond = IncidentId(3);
  o.pickup = kNoBody;
  o.drop = true;
  std::vector<uint8_t> mask(act.count);
  act.mask(o, mask.data());
  EXPECT_EQ(mask, (std::vector<uint8_t>{1, 1, 1, 0, 0, 1, 0, 1}));
  for (int k = 0; k < act.count; ++k) {
    const ResponderAction a = act.decode(k, o);
    EXPECT_EQ(act.encode(a, o), mask[k] ? k : act.stay) << k;
  }
  EXPECT_EQ(act.decode(act.move0 + 1, o).target, NodeId(11));
  EXPECT_EQ(act.decode(act.pickup, o).kind, ActionKind::stay) << "not allowed: stay";
}

TEST(Env, ConstraintMatrixAndTextComeFromTheSameEntities) {
  const ModelPtr model = load_model("layout-a-3x6.yaml");
  Env env(model);
  EnvStorage b(env.shapes());
  env.reset(5, b.obs());
  HeuristicPolicy greedy(PolicyKind::greedy);
  const int n = env.config().grid;
  EnvWorkspace ws;
  long cells = 0, keeps = 0;
  for (int step = 0; step < 120 && !env.done(); ++step) {
    env.step(greedy_actions(env, greedy), b.obs(), b.out());
    std::vector<uint8_t> mc(env.n_agents() * n * n);
    env.constraint_matrix(mc, ws);
    const std::vector<uint16_t> tokens = constraint_tokens(env, ws);
    const std::string text = tokens_to_text(tokens);
    long keep_entities = 0;
    for (int i = 0; i < env.n_agents(); ++i) {
      env.constraint_entities(i, ws);
      std::vector<uint8_t> mine(n * n, 0);
      for (const ConstraintEntity& e : ws.entities) mine[e.y * n + e.x] = 1;
      ASSERT_TRUE(std::equal(mine.begin(), mine.end(), mc.begin() + i * n * n)) << "step " << step;
      for (const ConstraintEntity& e : ws.entities)
        keep_entities += e.kind == ConstraintKind::keep_from_responder || e.kind == ConstraintKind::keep_from_agv;
    }
    long keep_clauses = 0;
    for (size_t at = text.find("KEEP"); at != std::string::npos; at = text.find("KEEP", at + 1)) ++keep_clauses;
    EXPECT_EQ(keep_clauses, keep_entities) << "step " << step << ": " << text;
    keeps += keep_entities;
    for (uint8_t v : mc) cells += v;
  }
  EXPECT_GT(cells, 0);
  EXPECT_GT(keeps, 0) << "responders leave the depot together";
}

TEST(Env, ConcurrentConstCallsAgree) {
  // Const views write only their caller's workspace: threads may share an Env.
  Env env(load_model("layout-a-3x6.yaml"));
  EnvStorage b(env.shapes());
  env.reset(9, b.obs());
  HeuristicPolicy greedy(PolicyKind::greedy);
  for (int step = 0; step < 40; ++step) env.step(greedy_actions(env, greedy), b.obs(), b.out());
  std::vector<float> state(env.state_size()), grids(env.n_agents() * env.grid_size());
  env.state(state);
  env.stacked_grids(grids);
  std::vector<std::thread> threads;
  std::vector<int> same(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      EnvWorkspace ws;
      std::vector<float> s2(env.state_size()), g2(env.n_agents() * env.grid_size()), nodes(env.node_count() * kNodeFeatures);
      std::vector<uint8_t> mc(env.n_agents() * env.config().grid * env.config().grid);
      for (int k = 0; k < 20; ++k) {
        env.state(s2, ws);
        env.stacked_grids(g2, ws);
        env.graph_snapshot(nodes);
        env.constraint_matrix(mc, ws);
      }
      same[t] = s2 == state && g2 == grids;
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) EXPECT_TRUE(same[t]) << t;
  EXPECT_TRUE(std::equal(grids.begin(), grids.end(), b.grid.begin())) << "stacked grids are the observation's grids";
}

TEST(Env, MoveSlotFeaturesSayWhereEachSlotLeads) {
  const ModelPtr model = load_model("layout-a-3x6.yaml");
  Env env(model);
  EnvStorage b(env.shapes());
  env.reset(4, b.obs());
  HeuristicPolicy greedy(PolicyKind::greedy);
  const Vec2 fs = model->scenario.floor.size;
  const size_t slots = 9 + 10 * env.config().max_incidents;  // after the agent's and the incidents' features
  int checked = 0, progress_checked = 0, shut = 0;
  for (int step = 0; step < 300 && !env.done(); ++step) {
    for (int i = 0; i < env.n_agents(); ++i) {
      const ActionOptions o = env.sim().options(ResponderId(i));
      const Responder& me = env.sim().state().responders[i];
      const float* f = b.vector.data() + i * env.vector_size() + slots;
      // The listed incidents, nearest by path first, as the vector part orders them.
      const OperationGraph& gp = model->layout.gp;
      const auto reachable = [&](NodeId x) { return model->layout.responder_reachable[x] != 0; };
      const NodeDistances from_me = gp.distances_from(nearest_node(model->context, me.place), reachable);
      std::vector<int> order;
      for (size_t q = 0; q < env.sim().state().incidents.size(); ++q)
        if (active(env.sim().state().incidents[q])) order.push_back(static_cast<int>(q));
      std::stable_sort(order.begin(), order.end(), [&](int a, int c) {
        return from_me[env.sim().state().incidents[a].node] < from_me[env.sim().state().incidents[c].node];
      });
      double best_gain = -2;
      const int stride = 8 + env.config().max_incidents;
      for (int k = 0; k < env.config().max_moves; ++k, f += stride) {
        if (k >= static_cast<int>(o.moves.size())) {
          for (int j = 0; j < stride; ++j) ASSERT_EQ(f[j], 0.0f) << "an empty slot is zeros";
          continue;
        }
        const Vec2 d = model->layout.gp.nodes[o.moves[k]].pos - me.pos;
        const double len = norm(d);
        ASSERT_GT(len, 0);
        EXPECT_NEAR(f[0], d.x / len, 1e-5);
        EXPECT_NEAR(f[1], d.y / len, 1e-5);
        if (me.place.at_node()) {
          const EdgeId e = model->context.edge_between(me.place.from, o.moves[k]);
          EXPECT_NEAR(f[2], model->layout.gp.edges[e].length / (fs.x + fs.y), 1e-5) << "the edge's length";
        }
        EXPECT_EQ(f[4], env.sim().state().node_blocked[o.moves[k]] ? 1.0f : 0.0f);
        for (int j = 0; j < env.config().max_incidents; ++j) {
          const float gain = f[8 + j];
          EXPECT_GE(gain, -1.0f);
          EXPECT_LE(gain, 1.0f);
          if (j >= static_cast<int>(order.size())) {
            EXPECT_EQ(gain, 0.0f) << "no incident listed there";
          }
        }
        if (!order.empty() && me.place.at_node()) {
          // The progress toward the nearest incident, from distances computed here.
          const Incident& nearest = env.sim().state().incidents[order[0]];
          const NodeId goal = responder_node_near(model->context, incident_position(model->context, env.sim().state(), nearest));
          const NodeDistances to = gp.distances_from(goal, reachable);
          const double len = model->layout.gp.edges[model->context.edge_between(me.place.from, o.moves[k])].length;
          const double want = std::clamp((to[me.place.from] - to[o.moves[k]]) / len, -1.0, 1.0);
          EXPECT_NEAR(f[8], want, 1e-5);
          const NodeDistances depot = gp.distances_from(model->context.depot_node, reachable);
          EXPECT_NEAR(f[7], std::clamp((depot[me.place.from] - depot[o.moves[k]]) / len, -1.0, 1.0), 1e-5) << "toward the depot";
          best_gain = std::max(best_gain, static_cast<double>(f[8]));
          ++progress_checked;
        }
        ++checked;
      }
      // Where a shortest way to the nearest incident is open (fallen cargo or
      // fire may shut its first node), a move slot says so.
      if (!order.empty() && me.place.at_node()) {
        const NodeId goal = responder_node_near(model->context, incident_position(model->context, env.sim().state(),
                                                                                   env.sim().state().incidents[order[0]]));
        const NodeDistances to = gp.distances_from(goal, reachable);
        bool open = false;
        for (auto l = gp.links_begin(me.place.from); l != gp.links_end(me.place.from); ++l)
          open = open || (std::abs(to[me.place.from] - to[l->node] - gp.edges[l->edge].length) < 1e-9 &&
                          std::find(o.moves.begin(), o.moves.end(), l->node) != o.moves.end());
        if (goal != me.place.from && open) {
          EXPECT_NEAR(best_gain, 1.0, 1e-5) << "a move on a shortest way to the nearest incident";
        }
        shut += goal != me.place.from && !open;
      }
      // The mask is still the tail.
      const float* tail = b.vector.data() + (i + 1) * env.vector_size() - env.n_actions();
      for (int k = 0; k < env.n_actions(); ++k) EXPECT_EQ(tail[k], b.mask[i * env.n_actions() + k]);
    }
    env.step(greedy_actions(env, greedy), b.obs(), b.out());
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(progress_checked, 20) << "incidents open while agents stood at nodes";
  EXPECT_LT(shut, progress_checked / 4) << "mostly a shortest way was open";
}

TEST(Env, ShapingPotentialIsMinusEachAgentsDistanceToItsNearestOpenIncident) {
  const ModelPtr model = load_model("layout-a-3x6.yaml");
  Env env(model);
  EnvStorage b(env.shapes());
  env.reset(4, b.obs());
  EXPECT_EQ(env.shaping_potential(b.vector), 0.0) << "nothing open at the start";
  HeuristicPolicy greedy(PolicyKind::greedy);
  const OperationGraph& gp = model->layout.gp;
  const Vec2 fs = model->scenario.floor.size;
  const auto reachable = [&](NodeId x) { return model->layout.responder_reachable[x] != 0; };
  int open_steps = 0;
  for (int step = 0; step < 300 && !env.done(); ++step) {
    double want = 0;
    for (int i = 0; i < env.n_agents(); ++i) {
      const NodeDistances d = gp.distances_from(nearest_node(model->context, env.sim().state().responders[i].place), reachable);
      double nearest = std::numeric_limits<double>::infinity();
      for (const Incident& inc : env.sim().state().incidents)
        if (inc.state == IncidentState::open) nearest = std::min(nearest, d[inc.node]);
      if (std::isfinite(nearest)) want -= nearest / (fs.x + fs.y);
    }
    open_steps += want < 0;
    EXPECT_NEAR(env.shaping_potential(b.vector), want, 1e-5) << "step " << step;
    env.step(greedy_actions(env, greedy), b.obs(), b.out());
  }
  EXPECT_GT(open_steps, 20);
  EXPECT_THROW(env.shaping_potential(std::span<const float>(b.vector).first(3)), ShapeError);
}

}  // namespace
}  // namespace wire::engine
