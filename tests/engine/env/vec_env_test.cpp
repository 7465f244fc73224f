// VecEnv: the same results whatever the thread count, and automatic reset.
#include "engine/env/vec_env.hpp"

#include <gtest/gtest.h>

#include "engine/base/rng.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

struct Run {
  std::vector<float> obs, rewards, costs;
  std::vector<uint8_t> masks, dones;
};

// Steps a VecEnv with random allowed actions (drawn from its masks, so the
// draws depend only on what the environments show).
std::vector<Run> drive(const Scenario& s, const Layout& L, int threads, int steps) {
  EnvConfig cfg;
  cfg.grid = 7;
  VecEnv v(s, L, 4, threads, cfg);
  const size_t na = v.n_agents(), nact = v.n_actions();
  Run r;
  r.obs.resize(4 * na * v.obs_size());
  r.masks.resize(4 * na * nact);
  r.rewards.resize(4 * na);
  r.costs.resize(4 * na * kCostKinds);
  r.dones.resize(4 * na);
  v.reset(77, r.obs.data(), r.masks.data());
  Rng rng(5);
  std::vector<int32_t> a(4 * na);
  std::vector<Run> out;
  for (int t = 0; t < steps; ++t) {
    for (size_t i = 0; i < a.size(); ++i) {
      std::vector<int> allowed;
      for (size_t k = 0; k < nact; ++k)
        if (r.masks[i * nact + k]) allowed.push_back(static_cast<int>(k));
      a[i] = allowed[static_cast<size_t>(rng.uniform_int(0, static_cast<int64_t>(allowed.size()) - 1))];
    }
    v.step(a.data(), r.obs.data(), r.masks.data(), r.rewards.data(), r.costs.data(), r.dones.data());
    out.push_back(r);
  }
  return out;
}

TEST(VecEnv, ResultsDoNotDependOnTheThreadCount) {
  const Scenario s = test::parse(test::minimal_scenario("episode: {duration: 60}\nincidents: {onset: [2, 30]}\n"));
  const Layout L = derive_layout(s);
  const auto one = drive(s, L, 1, 150);
  const auto two = drive(s, L, 2, 150);
  const auto three = drive(s, L, 3, 150);
  ASSERT_EQ(one.size(), two.size());
  for (size_t t = 0; t < one.size(); ++t) {
    ASSERT_EQ(one[t].obs, two[t].obs) << "step " << t;
    ASSERT_EQ(one[t].rewards, two[t].rewards) << "step " << t;
    ASSERT_EQ(one[t].costs, two[t].costs) << "step " << t;
    ASSERT_EQ(one[t].dones, two[t].dones) << "step " << t;
    ASSERT_EQ(one[t].obs, three[t].obs) << "step " << t;
  }
}

TEST(VecEnv, GoldenHashOnOneAndTwoThreads) {
  const Scenario s = load_scenario(test::repo_path("scenarios/layout-b-2x4.yaml"));
  const Layout L = derive_layout(s);
  auto hash = [&](int threads) {
    test::Hasher h;
    for (const auto& r : drive(s, L, threads, 60)) {
      h.add_all(r.obs);
      h.add_all(r.masks);
      h.add_all(r.rewards);
      h.add_all(r.costs);
      h.add_all(r.dones);
    }
    return h.value();
  };
  const uint64_t one = hash(1);
  EXPECT_EQ(one, hash(2));
  test::expect_golden_hash("vec_env.layout-b-2x4.random.seed77", one);
}

TEST(VecEnv, EpisodesResetThemselves) {
  const Scenario s = test::parse(test::minimal_scenario("episode: {duration: 20}\n"));
  const Layout L = derive_layout(s);
  VecEnv v(s, L, 3, 2);
  const size_t na = v.n_agents();
  std::vector<float> obs(3 * na * v.obs_size()), rew(3 * na), cost(3 * na * kCostKinds);
  std::vector<uint8_t> masks(3 * na * v.n_actions()), dones(3 * na);
  v.reset(1, obs.data(), masks.data());
  std::vector<int32_t> stay(3 * na, 0);
  int ends = 0;
  for (int t = 0; t < 50; ++t) {
    v.step(stay.data(), obs.data(), masks.data(), rew.data(), cost.data(), dones.data());
    ends += dones[0];
    for (int e = 0; e < 3; ++e) EXPECT_FALSE(v.env(e).done()) << "reset at once";
  }
  EXPECT_EQ(ends, 2);  // 20 decisions per episode
  EXPECT_EQ(v.episodes()[0], 2);
  EXPECT_NE(VecEnv::episode_seed(1, 0, 1), VecEnv::episode_seed(1, 1, 1));
}

}  // namespace
}  // namespace wire::engine
