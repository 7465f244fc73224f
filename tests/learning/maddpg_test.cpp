#include "learning/maddpg.hpp"

#include <gtest/gtest.h>

#include "learning/torch_ops.hpp"

namespace wire::learning {
namespace {

TEST(TorchOps, GumbelSoftmaxNeverPicksAMaskedActionAndPassesGradients) {
  auto gen = at::detail::createCPUGenerator(3);
  auto logits = torch::zeros({4000, 5}, torch::requires_grad());
  auto mask = torch::ones({4000, 5}, torch::kBool);
  mask.select(1, 1).fill_(false);
  mask.select(1, 4).fill_(false);
  auto y = gumbel_softmax(masked_logits(logits, mask), 1.0, gen);
  EXPECT_EQ(y.select(1, 1).abs().max().item<float>(), 0.0f);
  EXPECT_EQ(y.select(1, 4).abs().max().item<float>(), 0.0f);
  EXPECT_NEAR(y.sum(1).mean().item<float>(), 1.0f, 1e-5);
  // The argmax of a Gumbel sample is a sample of softmax(logits): uniform over the 3 allowed.
  auto picks = y.argmax(1);
  for (int a : {0, 2, 3}) EXPECT_NEAR((picks == a).to(torch::kFloat).mean().item<float>(), 1.0 / 3, 0.03);
  (y.select(1, 0) * 2.0).sum().backward();
  EXPECT_TRUE(logits.grad().defined());
  EXPECT_GT(logits.grad().select(1, 0).abs().sum().item<float>(), 0.0f);
  EXPECT_TRUE(torch::isfinite(logits.grad()).all().item<bool>());
  EXPECT_EQ(logits.grad().select(1, 1).abs().max().item<float>(), 0.0f);
}

TEST(TorchOps, OneHotArgmaxAndEntropy) {
  auto l = masked_logits(torch::tensor({{0.f, 3.f, 1.f}, {5.f, 0.f, 0.f}}),
                         torch::tensor({{1, 0, 1}, {1, 1, 1}}).to(torch::kBool));
  auto h = one_hot_argmax(l);
  EXPECT_TRUE(torch::equal(h, torch::tensor({{0.f, 0.f, 1.f}, {1.f, 0.f, 0.f}})));
  auto u = masked_logits(torch::zeros({1, 4}), torch::tensor({{1, 1, 0, 0}}).to(torch::kBool));
  EXPECT_NEAR(masked_entropy(u).item<float>(), std::log(2.0f), 1e-6);
}

TEST(TorchOps, EpsilonExplorationDrawsUniformlyAmongTheAllowedActions) {
  auto gen = at::detail::createCPUGenerator(5);
  auto mask = torch::ones({20000, 5}, torch::kBool);
  mask.select(1, 2).fill_(false);
  // The policy is sure of action 0; a quarter of the rows become uniform over 0, 1, 3, 4.
  auto logits = masked_logits(torch::tensor({9.f, 0.f, 0.f, 0.f, 0.f}).repeat({20000, 1}), mask);
  auto a = with_random_allowed(one_hot_argmax(logits), logits, 0.25, gen);
  EXPECT_EQ(a.select(1, 2).abs().max().item<float>(), 0.0f) << "a masked action is never drawn";
  EXPECT_TRUE(torch::equal(a.sum(1), torch::ones({20000}))) << "rows stay one-hot";
  auto picks = a.argmax(1);
  for (int k : {1, 3, 4}) EXPECT_NEAR((picks == k).to(torch::kFloat).mean().item<float>(), 0.25 / 4, 0.01) << k;
  EXPECT_NEAR((picks == 0).to(torch::kFloat).mean().item<float>(), 0.75 + 0.25 / 4, 0.01);
  EXPECT_TRUE(torch::equal(with_random_allowed(a, logits, 0.0, gen), a)) << "epsilon 0 changes nothing";
}

MultiEnvShapes small_shapes(int grid) {
  MultiEnvShapes s;
  s.envs = 2, s.agents = 2, s.actions = 4, s.vector_size = 3, s.state_size = 5, s.cost_kinds = 1;
  s.channels = grid ? 2 : 0, s.grid = grid, s.grid_size = size_t(s.channels) * grid * grid;
  return s;
}

void fill_batch(const MultiEnvShapes& s, int B, ReplayBatch& b) {
  engine::Rng rng(4);
  const size_t na = s.agents;
  auto rnd = [&](std::vector<float>& v, size_t n) {
    v.resize(n);
    for (auto& x : v) x = float(rng.uniform(-1, 1));
  };
  b.size = B;
  rnd(b.grid, B * na * s.grid_size), rnd(b.next_grid, B * na * s.grid_size);
  rnd(b.vector, B * na * s.vector_size), rnd(b.next_vector, B * na * s.vector_size);
  rnd(b.state, B * s.state_size), rnd(b.next_state, B * s.state_size);
  rnd(b.reward, B * na), rnd(b.cost, B * na);
  b.action.assign(B * na * s.actions, 0.0f);
  for (int k = 0; k < B * int(na); ++k) b.action[k * s.actions + k % s.actions] = 1;
  b.mask.assign(B * na * s.actions, 1), b.next_mask = b.mask;
  b.not_done.assign(B, 1.0f);
}

TEST(Maddpg, ActsOnlyOnAllowedActionsExploringOrNot) {
  for (int grid : {0, 5})
    for (bool shared : {false, true}) {
      const auto s = small_shapes(grid);
      TrainConfig cfg;
      cfg.share_parameters = shared;
      Maddpg m(s, cfg, 1);
      std::vector<float> g(s.envs * s.agents * s.grid_size, 0.5f), v(s.envs * s.agents * s.vector_size, 0.1f);
      std::vector<uint8_t> mask = {1, 0, 0, 1, 0, 1, 1, 0, 1, 1, 1, 1, 0, 0, 1, 0};
      std::vector<float> probs(s.envs * s.agents * s.actions);
      for (bool explore : {true, false})
        for (int rep = 0; rep < 20; ++rep) {
          m.act({g, v, mask}, explore, probs);
          for (size_t k = 0; k < probs.size(); ++k) {
            if (!mask[k]) {
              EXPECT_EQ(probs[k], 0.0f) << "grid " << grid << " shared " << shared;
            }
          }
          if (!explore)
            for (int r = 0; r < s.envs * s.agents; ++r) {
              float sum = 0;
              for (int a = 0; a < s.actions; ++a) sum += probs[r * s.actions + a];
              EXPECT_EQ(sum, 1.0f);
            }
        }
    }
}

TEST(Maddpg, UpdatesAreFiniteAndMoveTheCritic) {
  for (bool shared : {false, true}) {
    const auto s = small_shapes(5);
    TrainConfig cfg;
    cfg.share_parameters = shared;
    Maddpg m(s, cfg, 2);
    ReplayBatch b;
    fill_batch(s, 64, b);
    const UpdateStats first = m.update(b);
    UpdateStats last;
    for (int k = 0; k < 60; ++k) last = m.update(b);
    EXPECT_TRUE(std::isfinite(first.critic_loss) && std::isfinite(last.actor_loss));
    EXPECT_LT(last.critic_loss, first.critic_loss) << "shared " << shared;  // a fixed batch is fitted
    EXPECT_GT(last.entropy, 0.0);
  }
}

// A one-step task whose reward is the feature of the move chosen: slot k's
// feature sits in the vector part (and the state), action 1 + k takes it,
// action 0 earns 0. Critics that see the chosen move's features teach the
// actor to take the best slot.
TEST(Maddpg, CriticsThatSeeTheChosenMovesFeaturesTeachTheBestMove) {
  MultiEnvShapes s;
  s.envs = 1, s.agents = 1, s.actions = 3, s.vector_size = 2, s.state_size = 2, s.cost_kinds = 1;
  s.action_features = {0, 2, 1, 1};
  TrainConfig cfg;
  cfg.action_features = true;
  Maddpg m(s, cfg, 3);
  engine::Rng rng(9);
  const int B = 256;
  ReplayBatch b;
  b.size = B;
  for (int update = 0; update < 300; ++update) {
    b.vector.resize(B * 2), b.next_vector.resize(B * 2), b.reward.resize(B), b.cost.assign(B, 0);
    b.action.assign(B * 3, 0.0f), b.mask.assign(B * 3, 1), b.next_mask = b.mask, b.not_done.assign(B, 0.0f);
    for (int i = 0; i < B; ++i) {
      for (int k = 0; k < 2; ++k) b.vector[i * 2 + k] = b.next_vector[i * 2 + k] = float(rng.uniform(-1, 1));
      const int a = int(rng.uniform_int(0, 2));
      b.action[i * 3 + a] = 1;
      b.reward[i] = a == 0 ? 0.0f : b.vector[i * 2 + a - 1];
    }
    b.state = b.vector, b.next_state = b.next_vector;
    m.update(b);
  }
  int best = 0;
  const int tries = 200;
  std::vector<float> v(2), probs(3);
  std::vector<uint8_t> mask(3, 1);
  for (int t = 0; t < tries; ++t) {
    v = {float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1))};
    m.act({{}, v, mask}, false, probs);
    const int pick = int(std::max_element(probs.begin(), probs.end()) - probs.begin());
    const float gain[3] = {0.0f, v[0], v[1]};
    best += gain[pick] == *std::max_element(gain, gain + 3);
  }
  EXPECT_GT(best, tries * 85 / 100) << best << " of " << tries;
}

TEST(Maddpg, SavedBytesRestoreTheSameActionsAndOtherShapesAreRefused) {
  const auto s = small_shapes(0);
  TrainConfig cfg;
  Maddpg a(s, cfg, 5), b(s, cfg, 6);
  ReplayBatch batch;
  fill_batch(s, 32, batch);
  a.update(batch);
  b.load(a.save());
  EXPECT_TRUE(a.save() == b.save());
  std::vector<float> g, v(s.envs * s.agents * s.vector_size, 0.3f), pa(16), pb(16);
  std::vector<uint8_t> mask(16, 1);
  a.act({g, v, mask}, true, pa);
  b.act({g, v, mask}, true, pb);
  EXPECT_EQ(pa, pb);  // the noise generator travels too
  auto other = s;
  other.vector_size = 4;
  Maddpg c(other, cfg, 5);
  EXPECT_THROW(c.load(a.save()), std::runtime_error);
  EXPECT_THROW(c.load("not an archive"), std::runtime_error);
}

}  // namespace
}  // namespace wire::learning

namespace wire::learning {
namespace {

// Costs that are exactly linear in the joint action, c' = c + g(S)'u with g
// a fixed function of S: the pretrained cost models recover it.
TEST(Maddpg, CostModelsLearnALinearCostModel) {
  MultiEnvShapes s = small_shapes(0);
  s.envs = 4;
  TrainConfig cfg;
  Maddpg m(s, cfg, 9, true);
  ASSERT_TRUE(m.has_cost_models());
  const int NA = s.agents * s.actions, NK = s.agents * s.cost_kinds, S = int(s.state_size);
  auto g_true = [&](const float* st, int ik, int j) { return 0.5f * st[(ik + j) % S] - 0.2f * float(j % 3) + 0.1f * ik; };
  engine::Rng rng(2);
  CostSamples d;
  d.n = 4000;
  for (int k = 0; k < d.n; ++k) {
    std::vector<float> st(S), u(NA, 0.0f);
    for (auto& x : st) x = float(rng.uniform(-1, 1));
    for (int i = 0; i < s.agents; ++i) u[i * s.actions + rng.uniform_int(0, s.actions - 1)] = 1;
    d.state.insert(d.state.end(), st.begin(), st.end());
    d.action.insert(d.action.end(), u.begin(), u.end());
    for (int ik = 0; ik < NK; ++ik) {
      const float c = float(rng.uniform(0, 1));
      float next = c;
      for (int j = 0; j < NA; ++j) next += g_true(st.data(), ik, j) * u[j];
      d.cost.push_back(c);
      d.next_cost.push_back(next);
    }
  }
  engine::Rng fit(3);
  const auto losses = m.pretrain_cost_models(d, 30, 1e-3, fit);
  ASSERT_EQ(losses.size(), 30u);
  EXPECT_LT(losses.back(), 0.02 * losses.front());
  // Its sensitivities at fresh states, against the truth. On the simplices
  // g'u cannot tell g from g plus a constant per agent's block: compare
  // the blocks centred.
  std::vector<float> st(s.envs * S), g(s.envs * NK * NA);
  for (auto& x : st) x = float(rng.uniform(-1, 1));
  m.cost_sensitivities(st, g);
  double err = 0, scale = 0;
  for (int e = 0; e < s.envs; ++e)
    for (int ik = 0; ik < NK; ++ik)
      for (int i = 0; i < s.agents; ++i) {
        double mt = 0, mg = 0;
        for (int a = 0; a < s.actions; ++a) {
          mt += g_true(st.data() + e * S, ik, i * s.actions + a) / s.actions;
          mg += g[(e * NK + ik) * NA + i * s.actions + a] / s.actions;
        }
        for (int a = 0; a < s.actions; ++a) {
          const int j = i * s.actions + a;
          const double t = g_true(st.data() + e * S, ik, j) - mt, got = g[(e * NK + ik) * NA + j] - mg;
          err += (got - t) * (got - t), scale += t * t;
        }
      }
  EXPECT_LT(std::sqrt(err / scale), 0.15);
  // Saved and loaded with the networks; a run without cost models refuses them.
  Maddpg back(s, cfg, 1, true);
  back.load(m.save());
  std::vector<float> g2(g.size());
  back.cost_sensitivities(st, g2);
  EXPECT_EQ(g, g2);
  Maddpg plain(s, cfg, 1, false);
  EXPECT_THROW(plain.load(m.save()), std::runtime_error);
}

}  // namespace
}  // namespace wire::learning
