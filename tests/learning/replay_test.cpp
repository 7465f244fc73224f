#include "learning/replay.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace wire::learning {
namespace {

// A fake env of 1 agent: observation vector = [t], grid = [t/10 in one cell],
// state = [t], action = [t], reward = t.
struct Fake {
  MultiEnvShapes sh;
  std::vector<float> grid, vec, fgrid, fvec, reward, cost, state, fstate, act;
  std::vector<uint8_t> mask, fmask, term, trunc;
  explicit Fake(int envs) {
    sh.envs = envs, sh.agents = 1, sh.actions = 2, sh.channels = 1, sh.grid = 1, sh.grid_size = 1;
    sh.vector_size = 1, sh.state_size = 1, sh.cost_kinds = 1;
    grid.resize(envs), vec.resize(envs), fgrid.resize(envs), fvec.resize(envs), reward.resize(envs);
    cost.resize(envs), state.resize(envs), fstate.resize(envs), act.resize(envs * 2);
    mask.assign(envs * 2, 1), fmask.assign(envs * 2, 1), term.resize(envs), trunc.resize(envs);
  }
  void observe(int e, float t) { vec[e] = t, grid[e] = t / 10, state[e] = t; }
  engine::ObsBuffers obs() { return {grid, vec, mask}; }
  engine::VecBuffers vb() { return {obs(), {reward, cost}, term, trunc, {fgrid, fvec, fmask}, fstate}; }
};

TEST(Replay, NextObservationIsTheFollowingRowAndTheFinalOneAtEpisodeEnds) {
  Fake f(1);
  Replay r(f.sh, 64);
  f.observe(0, 0);
  r.start(f.obs(), f.state);
  // Episode of 3 steps: t = 0, 1, 2; the final observation is 3 (truncated),
  // then the next episode starts at 100.
  for (int t = 0; t < 3; ++t) {
    f.act = {float(t), 0}, f.reward[0] = float(t), f.cost[0] = 0.5f;
    f.trunc[0] = t == 2, f.term[0] = 0;
    if (t == 2) {
      f.fvec[0] = 3, f.fgrid[0] = 0.3f, f.fstate[0] = 3, f.observe(0, 100);
    } else {
      f.observe(0, float(t + 1));
    }
    r.add(f.act, f.vb(), f.state);
  }
  EXPECT_EQ(r.size(), 3u);
  engine::Rng rng(1);
  ReplayBatch b;
  r.sample(rng, 200, b);
  for (int k = 0; k < b.size; ++k) {
    const float t = b.vector[k];
    ASSERT_TRUE(t == 0 || t == 1 || t == 2) << t;  // the final row (3) and the pending one (100) never
    EXPECT_EQ(b.next_vector[k], t + 1);
    EXPECT_EQ(b.next_state[k], t + 1);
    EXPECT_EQ(b.action[2 * k], t);
    EXPECT_EQ(b.reward[k], t);
    EXPECT_EQ(b.cost[k], 0.5f);
    EXPECT_NEAR(b.grid[k], t / 10, 0.5 / 255 + 1e-6);  // uint8 quantisation
    EXPECT_EQ(b.not_done[k], 1.0f);            // truncated: bootstrapped
  }
  EXPECT_EQ(r.bytes_per_row(), 1u + 2 + 1 + 4 * (1 + 1 + 2 + 1 + 1));
}

TEST(Replay, TerminatedTransitionsDoNotBootstrap) {
  Fake f(1);
  Replay r(f.sh, 16);
  f.observe(0, 0);
  r.start(f.obs(), f.state);
  f.term[0] = 1;
  f.fvec[0] = 1, f.observe(0, 50);
  r.add(f.act, f.vb(), f.state);
  engine::Rng rng(1);
  ReplayBatch b;
  r.sample(rng, 10, b);
  for (int k = 0; k < b.size; ++k) {
    EXPECT_EQ(b.next_vector[k], 1.0f);
    EXPECT_EQ(b.not_done[k], 0.0f);
  }
}

TEST(Replay, WrapsAroundKeepingTheNewestTransitions) {
  Fake f(2);
  Replay r(f.sh, 20);  // 10 rows per environment
  f.observe(0, 0), f.observe(1, 1000);
  r.start(f.obs(), f.state);
  for (int t = 0; t < 50; ++t) {
    f.term = {0, 0}, f.trunc = {0, 0};
    f.observe(0, float(t + 1)), f.observe(1, float(1001 + t));
    f.act = {float(t), 0, float(1000 + t), 0};
    r.add(f.act, f.vb(), f.state);
  }
  EXPECT_EQ(r.size(), 18u);  // 10 rows each, one pending
  engine::Rng rng(3);
  ReplayBatch b;
  r.sample(rng, 500, b);
  for (int k = 0; k < b.size; ++k) {
    const float t = b.vector[k] >= 1000 ? b.vector[k] - 1000 : b.vector[k];
    EXPECT_GE(t, 41);  // the oldest of the last 9 transitions
    EXPECT_EQ(b.next_vector[k], b.vector[k] + 1);
    EXPECT_EQ(b.action[2 * k], b.vector[k]);
  }
}

TEST(Replay, SavesAndLoadsBackExactly) {
  Fake f(1);
  Replay r(f.sh, 32);
  f.observe(0, 0);
  r.start(f.obs(), f.state);
  for (int t = 0; t < 5; ++t) {
    f.observe(0, float(t + 1));
    f.act = {float(t), 1};
    r.add(f.act, f.vb(), f.state);
  }
  std::stringstream io;
  r.save(io);
  Replay back(f.sh, 32);
  back.load(io);
  EXPECT_EQ(back.size(), r.size());
  engine::Rng a(5), b(5);
  ReplayBatch x, y;
  r.sample(a, 50, x);
  back.sample(b, 50, y);
  EXPECT_EQ(x.vector, y.vector);
  EXPECT_EQ(x.next_vector, y.next_vector);
  Replay other(f.sh, 64);
  std::stringstream again;
  r.save(again);
  EXPECT_THROW(other.load(again), std::runtime_error);
  std::string cut = io.str();
  std::stringstream half(cut.substr(0, cut.size() / 2));
  EXPECT_THROW(back.load(half), std::runtime_error);
}

}  // namespace
}  // namespace wire::learning
