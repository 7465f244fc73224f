#include "learning/mpe_spread.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wire::learning {
namespace {

struct Bufs : engine::EnvStorage {
  explicit Bufs(const MultiEnvShapes& s) : engine::EnvStorage(env_shapes(s), s.envs) {}
};

// Places agents and landmarks by hand after a reset.
void place(MpeSpread& env, std::vector<std::array<double, 2>> agents, std::vector<std::array<double, 2>> marks) {
  auto& w = env.world(0);
  w.agent_pos = agents;
  w.landmark = marks;
  for (auto& v : w.agent_vel) v = {0, 0};
}

TEST(MpeSpread, ShapesAreSimpleSpreads) {
  MpeSpread env(2);
  EXPECT_EQ(env.shapes().agents, 3);
  EXPECT_EQ(env.shapes().actions, 5);
  EXPECT_EQ(env.shapes().vector_size, 18u);  // vel 2, pos 2, landmarks 6, others 4, comm 4
  EXPECT_EQ(env.shapes().state_size, 54u);
  EXPECT_EQ(env.shapes().episode_steps, 25);
}

TEST(MpeSpread, ActionIsAForceOfFiveIntegratedWithDamping) {
  MpeSpread env(1);
  Bufs b(env.shapes());
  env.reset(1, b.obs());
  place(env, {{0, 0}, {2, 0}, {0, 2}}, {{5, 5}, {6, 6}, {7, 7}});
  // Agent 0 pushes +x, agent 1 -y, agent 2 nothing: v = 0.1 * 5, x += 0.1 v.
  std::vector<int32_t> a = {1, 4, 0};
  env.step(a, b.vec());
  const auto& w = env.world(0);
  EXPECT_DOUBLE_EQ(w.agent_vel[0][0], 0.5);
  EXPECT_DOUBLE_EQ(w.agent_pos[0][0], 0.05);
  EXPECT_DOUBLE_EQ(w.agent_pos[1][1], -0.05);
  EXPECT_DOUBLE_EQ(w.agent_pos[2][0], 0.0);
  // Second step: damping 0.25 then the force again: v = 0.75 * 0.5 + 0.5.
  env.step(a, b.vec());
  EXPECT_NEAR(w.agent_vel[0][0], 0.875, 1e-12);
  EXPECT_NEAR(w.agent_pos[0][0], 0.05 + 0.0875, 1e-12);
}

TEST(MpeSpread, RelaxedActionsMixTheForces) {
  MpeSpread env(1);
  Bufs b(env.shapes());
  env.reset(1, b.obs());
  place(env, {{0, 0}, {2, 0}, {0, 2}}, {{5, 5}, {6, 6}, {7, 7}});
  std::vector<float> p = {0.2f, 0.5f, 0.1f, 0.15f, 0.05f, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0};
  env.step_relaxed(p, b.vec());
  EXPECT_NEAR(env.world(0).agent_vel[0][0], 0.1 * 5 * (0.5 - 0.1), 1e-7);
  EXPECT_NEAR(env.world(0).agent_vel[0][1], 0.1 * 5 * (0.15 - 0.05), 1e-7);
}

TEST(MpeSpread, SoftContactPushesOverlappingAgentsApart) {
  MpeSpread env(1);
  Bufs b(env.shapes());
  env.reset(1, b.obs());
  // 0.2 apart, 0.1 inside each other: penetration = log(1 + e^100) * 1e-3 = 0.1
  // (to 1e-40), force 1e2 * 0.1 = 10 along the centre line.
  place(env, {{0, 0}, {0.2, 0}, {5, 5}}, {{-5, -5}, {-6, -6}, {-7, -7}});
  std::vector<int32_t> a = {0, 0, 0};
  env.step(a, b.vec());
  const auto& w = env.world(0);
  EXPECT_NEAR(w.agent_vel[0][0], -1.0, 1e-9);
  EXPECT_NEAR(w.agent_vel[1][0], 1.0, 1e-9);
  EXPECT_NEAR(w.agent_pos[0][0], -0.1, 1e-9);
  EXPECT_DOUBLE_EQ(w.agent_vel[2][0], 0.0);  // 6 m away: the force is e^-6000-small
}

TEST(MpeSpread, RewardIsTheTeamsSumWithSelfCollisionAndObservationIsLaidOutAsMpe) {
  MpeSpread env(1);
  Bufs b(env.shapes());
  env.reset(1, b.obs());
  // Agents 0 and 1 touch (0.25 < 0.3) and push into each other with the
  // force the contact pushes back with (1e2 * 0.05 = 5): they stay touching.
  place(env, {{0, 0}, {0.25, 0}, {3, 0}}, {{0, 1}, {1, 1}, {3, 0.5}});
  std::vector<int32_t> a = {1, 2, 0};
  env.step(a, b.vec());
  const auto& w = env.world(0);
  auto d = [](auto p, auto q) { return std::hypot(p[0] - q[0], p[1] - q[1]); };
  double lm = 0;
  for (const auto& l : w.landmark) lm += std::min({d(w.agent_pos[0], l), d(w.agent_pos[1], l), d(w.agent_pos[2], l)});
  ASSERT_LT(d(w.agent_pos[0], w.agent_pos[1]), 0.3);
  // Each agent: -lm - 1 (itself) - others touched; agents 0 and 1 touch each other.
  const double team = 3 * (-lm) - 3 - 2;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(b.reward[i], team, 1e-5);
  EXPECT_EQ(b.cost[0], 1.0f);
  EXPECT_EQ(b.cost[2], 0.0f);
  // Agent 2's observation: vel, pos, landmarks relative, others relative, zeros.
  const float* o = b.vector.data() + 2 * 18;
  EXPECT_FLOAT_EQ(o[2], float(w.agent_pos[2][0]));
  EXPECT_FLOAT_EQ(o[4], float(w.landmark[0][0] - w.agent_pos[2][0]));
  EXPECT_FLOAT_EQ(o[10], float(w.agent_pos[0][0] - w.agent_pos[2][0]));
  EXPECT_FLOAT_EQ(o[12], float(w.agent_pos[1][0] - w.agent_pos[2][0]));
  for (int k = 14; k < 18; ++k) EXPECT_EQ(o[k], 0.0f);
}

TEST(MpeSpread, EpisodesTruncateAt25StepsWithTheFinalObservationAside) {
  MpeSpread env(2);
  Bufs b(env.shapes());
  env.reset(7, b.obs());
  const std::vector<float> first(b.vector.begin(), b.vector.end());
  std::vector<int32_t> a(6, 1);
  for (int t = 1; t <= 25; ++t) {
    const auto& info = env.step(a, b.vec());
    EXPECT_EQ(info[0].truncated, t == 25);
    EXPECT_FALSE(info[0].terminated);
  }
  EXPECT_EQ(env.episodes()[0], 1);
  // The final observation is the 25th step's; the new one starts episode 1.
  EXPECT_NE(b.final_vector[0], b.vector[0]);
  EXPECT_NE(std::vector<float>(b.vector.begin(), b.vector.end()), first);
  EXPECT_FLOAT_EQ(b.final_state[2], b.final_vector[2]);  // the state is every agent's observation
  // Same seed, same episodes.
  MpeSpread again(2);
  Bufs c(again.shapes());
  again.reset(7, c.obs());
  EXPECT_EQ(std::vector<float>(c.vector.begin(), c.vector.end()), first);
}

// The random policy's figures, against an independent implementation of the
// rules (2,000 episodes): return -694 +- 144, landmark distance 2.06 a step.
TEST(MpeSpread, RandomPolicyScoresAsPublished) {
  const int envs = 20, episodes = 2000;
  MpeSpread env(envs);
  Bufs b(env.shapes());
  env.reset(2024, b.obs());
  engine::Rng rng(99);
  std::vector<int32_t> a(envs * 3);
  std::vector<double> ret, dist;
  while (int(ret.size()) < episodes) {
    for (auto& x : a) x = int32_t(rng.uniform_int(0, 4));
    const auto& info = env.step(a, b.vec());
    for (int e = 0; e < envs; ++e)
      if (info[e].truncated) {
        ret.push_back(env.finished_metrics(e)[0]);
        dist.push_back(env.finished_metrics(e)[1]);
      }
  }
  double mean = 0, sd = 0, dm = 0;
  for (double r : ret) mean += r / ret.size();
  for (double r : ret) sd += (r - mean) * (r - mean) / (ret.size() - 1);
  for (double x : dist) dm += x / dist.size();
  sd = std::sqrt(sd);
  EXPECT_NEAR(mean, -694, 15);  // 144 / sqrt(2000) = 3.2 standard error each
  EXPECT_NEAR(sd, 144, 15);
  EXPECT_NEAR(dm, 2.06, 0.05);
}

TEST(MpeSpread, OwnLandmarkVariantPaysOwnDistanceAndCostsNearness) {
  SpreadConfig c;
  c.own_landmark = true;
  MpeSpread env(1, c);
  EXPECT_EQ(env.shapes().cost_kinds, 2);  // one per other agent
  Bufs b(env.shapes());
  env.reset(1, b.obs());
  place(env, {{0, 0}, {0.5, 0}, {3, 0}}, {{0, 1}, {1, 1}, {3, 0.5}});
  std::vector<int32_t> a = {0, 0, 0};
  env.step(a, b.vec());
  const auto& w = env.world(0);
  auto d2 = [&](int i, int j) {
    const double dx = w.agent_pos[i][0] - w.agent_pos[j][0], dy = w.agent_pos[i][1] - w.agent_pos[j][1];
    return dx * dx + dy * dy;
  };
  EXPECT_NEAR(b.reward[2], -std::hypot(w.agent_pos[2][0] - 3, w.agent_pos[2][1] - 0.5), 1e-6);
  // Agent 0's costs: 0.33 - d^2 to agents 1 and 2; 0.5 apart is 0.25 < 0.33: violated.
  EXPECT_NEAR(b.cost[0], 0.33 - d2(0, 1), 1e-6);
  EXPECT_GT(b.cost[0], 0.0f);
  EXPECT_NEAR(b.cost[1], 0.33 - d2(0, 2), 1e-5);
  EXPECT_LT(b.cost[1], 0.0f);
  EXPECT_NEAR(b.cost[2 * 2 + 0], 0.33 - d2(2, 0), 1e-5);  // agent 2's first other is agent 0
  std::vector<float> now(6);
  env.state_costs(now);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(now[k], b.cost[k]);  // the state's costs are the step's
}

TEST(MpeSpread, BadActionsAreShapeErrors) {
  MpeSpread env(1);
  Bufs b(env.shapes());
  env.reset(1, b.obs());
  std::vector<int32_t> bad = {0, 5, 0}, few = {0, 0};
  EXPECT_THROW(env.step(bad, b.vec()), engine::ShapeError);
  EXPECT_THROW(env.step(few, b.vec()), engine::ShapeError);
}

}  // namespace
}  // namespace wire::learning
