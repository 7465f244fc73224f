// VecEnv: the same results whatever the thread count, automatic reset with
// the final observation kept, one seeding rule with `wire simulate`, and
// errors that reach the caller.
#include "engine/env/vec_env.hpp"

#include <gtest/gtest.h>

#include "engine/base/rng.hpp"
#include "engine/env/env_buffers.hpp"
#include "engine/policy/policy.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

struct Run {
  std::vector<float> grid, vector, reward, cost;
  std::vector<uint8_t> mask, terminated, truncated;
};

// Steps a VecEnv with random allowed actions (drawn from its masks, so the
// draws depend only on what the environments show).
std::vector<Run> drive(const ModelPtr& model, int threads, int steps) {
  EnvConfig cfg;
  cfg.grid = 7;
  VecEnv v(model, 4, threads, cfg);
  EnvStorage b(v.shapes(), 4);
  v.reset(77, b.obs());
  Rng rng(5);
  std::vector<Run> out;
  for (int t = 0; t < steps; ++t) {
    random_allowed_actions(rng, b.mask, v.n_actions(), b.actions);
    v.step(b.actions, b.vec());
    out.push_back({b.grid, b.vector, b.reward, b.cost, b.mask, b.terminated, b.truncated});
  }
  return out;
}

TEST(VecEnv, ResultsDoNotDependOnTheThreadCount) {
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario("episode: {duration: 60}\nincidents: {onset: [2, 30]}\n")));
  const auto one = drive(model, 1, 150);
  const auto two = drive(model, 2, 150);
  const auto three = drive(model, 3, 150);
  ASSERT_EQ(one.size(), two.size());
  for (size_t t = 0; t < one.size(); ++t) {
    ASSERT_EQ(one[t].grid, two[t].grid) << "step " << t;
    ASSERT_EQ(one[t].vector, two[t].vector) << "step " << t;
    ASSERT_EQ(one[t].reward, two[t].reward) << "step " << t;
    ASSERT_EQ(one[t].cost, two[t].cost) << "step " << t;
    ASSERT_EQ(one[t].truncated, two[t].truncated) << "step " << t;
    ASSERT_EQ(one[t].grid, three[t].grid) << "step " << t;
    ASSERT_EQ(one[t].vector, three[t].vector) << "step " << t;
  }
}

// The VecEnv's environments changed seeds (one rule with `wire simulate`:
// episode_seed) and its buffers split grid from vector parts, so this hash
// was re-recorded with that change.
TEST(VecEnv, GoldenHashOnOneAndTwoThreads) {
  const ModelPtr model = Model::load(test::repo_path("scenarios/layout-b-2x4.yaml"));
  auto hash = [&](int threads) {
    test::Hasher h;
    for (const auto& r : drive(model, threads, 60)) {
      h.add_all(r.grid);
      h.add_all(r.vector);
      h.add_all(r.mask);
      h.add_all(r.reward);
      h.add_all(r.cost);
      h.add_all(r.terminated);
      h.add_all(r.truncated);
    }
    return h.value();
  };
  const uint64_t one = hash(1);
  EXPECT_EQ(one, hash(2));
  test::expect_golden_hash("vec_env.layout-b-2x4.random.seed77", one);
}

TEST(VecEnv, EpisodesResetThemselvesAndKeepTheFinalObservation) {
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario("episode: {duration: 20}\n")));
  VecEnv v(model, 3, 2);
  EnvStorage b(v.shapes(), 3);
  v.reset(1, b.obs());
  // A twin of environment 1, stepped alone, shows what its episode ends on.
  Env twin(model);
  EnvStorage tb(twin.shapes());
  twin.reset(episode_seed(1, 1, 0), tb.obs());
  const size_t na = v.n_agents();
  std::vector<int32_t> stay(na, 0);
  int ends = 0;
  for (int t = 0; t < 50; ++t) {
    const std::vector<StepInfo>& info = v.step(b.actions, b.vec());
    ends += b.truncated[0];
    for (int e = 0; e < 3; ++e) {
      EXPECT_FALSE(v.env(e).done()) << "reset at once";
      EXPECT_EQ(info[e].truncated, b.truncated[e] != 0);
      EXPECT_FALSE(b.terminated[e]) << "the time limit truncates";
    }
    if (t < 20) {
      const StepInfo ti = twin.step(stay, tb.obs(), tb.out());
      if (ti.done()) {
        ASSERT_TRUE(b.truncated[1]) << t;
        const size_t g = na * v.shapes().grid_size, k = na * v.shapes().vector_size, m = na * v.n_actions();
        EXPECT_TRUE(std::equal(tb.grid.begin(), tb.grid.end(), b.final_grid.begin() + g));
        EXPECT_TRUE(std::equal(tb.vector.begin(), tb.vector.end(), b.final_vector.begin() + k));
        EXPECT_TRUE(std::equal(tb.mask.begin(), tb.mask.end(), b.final_mask.begin() + m));
        std::vector<float> state(twin.state_size());
        twin.state(state);
        EXPECT_TRUE(std::equal(state.begin(), state.end(), b.final_state.begin() + twin.state_size()));
        // ... while `obs` already holds the next episode's first observation.
        Env next(model);
        EnvStorage nb(next.shapes());
        next.reset(episode_seed(1, 1, 1), nb.obs());
        EXPECT_TRUE(std::equal(nb.vector.begin(), nb.vector.end(), b.vector.begin() + k));
      }
    }
  }
  EXPECT_EQ(ends, 2);  // 20 decisions per episode
  EXPECT_EQ(v.episodes()[0], 2);
  EXPECT_NE(episode_seed(1, 0, 1), episode_seed(1, 1, 1));
}

TEST(VecEnv, EnvironmentZeroIsWireSimulate) {
  // `wire simulate --seed S` runs episode e from episode_seed(S, 0, e); so
  // does environment 0 of a VecEnv reset with S.
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario("episode: {duration: 15}\nincidents: {onset: [2, 10]}\n")));
  const uint64_t seed = 42;
  VecEnv v(model, 2, 2);
  EnvStorage b(v.shapes(), 2);
  v.reset(seed, b.obs());
  HeuristicPolicy in_vec(PolicyKind::greedy);
  for (int episode = 0; episode < 2; ++episode) {
    Simulation sim(model);
    sim.reset(episode_seed(seed, 0, episode));
    HeuristicPolicy alone(PolicyKind::greedy);
    in_vec.reset();
    for (;;) {
      const std::vector<ResponderAction> ra = in_vec.act(v.env(0).sim());
      for (int i = 0; i < v.n_agents(); ++i) b.actions[i] = v.env(0).action_index(i, ra[i]);
      const bool done = v.step(b.actions, b.vec())[0].done();
      sim.step(alone.act(sim));
      ASSERT_EQ(done, sim.done()) << "episode " << episode;
      if (done) break;  // the env has reset; `sim` holds the finished episode
      ASSERT_EQ(metric_list(v.env(0).sim().metrics()), metric_list(sim.metrics())) << "episode " << episode;
    }
    EXPECT_EQ(v.episodes()[0], episode + 1);
  }
}

TEST(VecEnv, KeepsTheFinishedEpisodesMetricsAndResetsFromGivenEpisodes) {
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario("episode: {duration: 15}\nincidents: {onset: [2, 10]}\n")));
  VecEnv v(model, 2, 1);
  EnvStorage b(v.shapes(), 2);
  // Environment 1 starts at its episode 3: what a resumed run does.
  const std::vector<int> first = {0, 3};
  v.reset(9, b.obs(), first);
  EXPECT_EQ(v.episodes(), first);
  Simulation sim(model);
  sim.reset(episode_seed(9, 1, 3));
  while (!v.step(b.actions, b.vec())[1].done()) sim.step(std::vector<ResponderAction>(v.n_agents()));
  sim.step(std::vector<ResponderAction>(v.n_agents()));
  ASSERT_TRUE(sim.done());
  // Stay (action 0) is what both ran; the env has reset, the metrics kept.
  EXPECT_EQ(metric_list(v.finished_metrics(1)), metric_list(sim.metrics()));
  EXPECT_EQ(v.episodes()[1], 4);
  EXPECT_THROW(v.reset(9, b.obs(), std::vector<int>{0}), ShapeError);
}

TEST(VecEnv, AWorkersExceptionReachesTheCallerAndThePoolGoesOn) {
  const ModelPtr model = Model::make(test::parse(test::minimal_scenario("episode: {duration: 30}\n")));
  for (int threads : {1, 2}) {
    VecEnv v(model, 4, threads);
    EnvStorage b(v.shapes(), 4);
    v.reset(3, b.obs());
    // An action out of range in environment 3 only: its env throws, on
    // whichever thread steps it.
    b.actions[3 * v.n_agents()] = 999;
    EXPECT_THROW(v.step(b.actions, b.vec()), ShapeError) << threads << " threads";
    b.actions[3 * v.n_agents()] = 0;
    for (int t = 0; t < 5; ++t) v.step(b.actions, b.vec());
    // Environments 0..2 stepped six times, environment 3 five.
    EXPECT_DOUBLE_EQ(v.env(0).sim().state().time, 6.0);
    EXPECT_DOUBLE_EQ(v.env(3).sim().state().time, 5.0);
  }
}

TEST(VecEnv, WrongSizesAreRefusedBeforeAnythingMoves) {
  const ModelPtr model = Model::load(test::repo_path("scenarios/layout-a-2x4.yaml"));
  VecEnv v(model, 2, 2);
  EnvStorage b(v.shapes(), 2), one(v.shapes(), 1);
  EXPECT_THROW(v.reset(1, one.obs()), ShapeError);
  v.reset(1, b.obs());
  VecBuffers bad = b.vec();
  bad.truncated = one.truncated;
  EXPECT_THROW(v.step(b.actions, bad), ShapeError);
  EXPECT_THROW(v.step(one.actions, b.vec()), ShapeError);
  EXPECT_DOUBLE_EQ(v.env(0).sim().state().time, 0.0);
}

TEST(VecEnv, BatchedViewsEqualEachEnvironments) {
  const ModelPtr model = Model::load(test::repo_path("scenarios/layout-a-2x4.yaml"));
  VecEnv v(model, 3, 2);
  EnvStorage b(v.shapes(), 3);
  v.reset(8, b.obs());
  Rng rng(1);
  for (int t = 0; t < 25; ++t) {
    random_allowed_actions(rng, b.mask, v.n_actions(), b.actions);
    v.step(b.actions, b.vec());
  }
  const EnvShapes& sh = v.shapes();
  const size_t n2 = static_cast<size_t>(sh.grid) * sh.grid;
  std::vector<float> state(3 * sh.state_size), grids(3 * sh.agents * sh.grid_size), nodes(3 * sh.nodes * kNodeFeatures);
  std::vector<uint8_t> mc(3 * sh.agents * n2);
  v.state(state);
  v.stacked_grids(grids);
  v.graph_snapshot(nodes);
  v.constraint_matrix(mc);
  EXPECT_EQ(grids, b.grid);
  for (int e = 0; e < 3; ++e) {
    std::vector<float> s1(sh.state_size), n1(sh.nodes * kNodeFeatures);
    std::vector<uint8_t> m1(sh.agents * n2);
    v.env(e).state(s1);
    v.env(e).graph_snapshot(n1);
    v.env(e).constraint_matrix(m1);
    EXPECT_TRUE(std::equal(s1.begin(), s1.end(), state.begin() + e * sh.state_size));
    EXPECT_TRUE(std::equal(n1.begin(), n1.end(), nodes.begin() + e * n1.size()));
    EXPECT_TRUE(std::equal(m1.begin(), m1.end(), mc.begin() + e * m1.size()));
  }
  // The relaxed step picks the best allowed action, as Env's does.
  std::vector<float> probs(3 * sh.agents * sh.actions, 0.0f);
  for (size_t i = 0; i < probs.size(); i += sh.actions) probs[i] = 1.0f;  // stay everywhere
  const double before = v.env(0).sim().state().time;
  v.step_relaxed(probs, b.vec());
  EXPECT_DOUBLE_EQ(v.env(0).sim().state().time, before + 1);
}

TEST(VecEnv, EnvironmentsShareOneModel) {
  const ModelPtr model = Model::load(test::repo_path("scenarios/layout-a-2x4.yaml"));
  VecEnv v(model, 3, 1);
  for (int e = 0; e < 3; ++e) EXPECT_EQ(v.env(e).model().get(), model.get());
  EXPECT_EQ(&v.env(1).sim().context(), &model->context);
}

}  // namespace
}  // namespace wire::engine
