#include "learning/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

namespace wire::learning {

double EvalResult::mean(size_t m) const {
  double s = 0;
  for (const auto& e : episodes) s += e[m];
  return episodes.empty() ? 0 : s / double(episodes.size());
}

double EvalResult::std(size_t m) const {
  if (episodes.size() < 2) return 0;
  const double mu = mean(m);
  double s = 0;
  for (const auto& e : episodes) s += (e[m] - mu) * (e[m] - mu);
  return std::sqrt(s / double(episodes.size() - 1));
}

EvalResult evaluate(MultiEnv& env, uint64_t seed, int episodes, const std::string& name, const PolicyFn& policy) {
  const MultiEnvShapes& sh = env.shapes();
  engine::EnvStorage b(env_shapes(sh), sh.envs);
  std::vector<float> probs(size_t(sh.envs) * sh.agents * sh.actions);
  std::vector<uint8_t> starting(sh.envs, 1);
  const engine::ObsBuffers obs = b.obs();
  engine::VecBuffers vb = b.vec();
  vb.final_state = {};  // not needed here
  env.set_episodes(std::vector<int>(sh.envs, 0));
  env.reset(seed, obs);
  EvalResult r;
  r.policy = name;
  r.names = env.episode_metric_names();
  // Rounds of one episode per environment; environment e's k-th episode is
  // kept at k * envs + e, so every policy keeps the same ones.
  const int rounds = (episodes + sh.envs - 1) / sh.envs;
  std::vector<std::vector<double>> slot(size_t(rounds) * sh.envs);
  std::vector<int> done(sh.envs, 0);
  int remaining = rounds * sh.envs;
  while (remaining > 0) {
    policy(obs, starting, probs);
    const auto& info = env.step_relaxed(probs, vb);
    for (int e = 0; e < sh.envs; ++e) {
      starting[e] = info[e].done();
      if (!info[e].done()) continue;
      if (done[e] < rounds) {
        const auto m = env.finished_metrics(e);
        slot[size_t(done[e]) * sh.envs + e].assign(m.begin(), m.end());
        --remaining;
      }
      ++done[e];
    }
  }
  slot.resize(episodes);
  r.episodes = std::move(slot);
  return r;
}

PolicyFn random_policy(const MultiEnvShapes& sh, uint64_t seed) {
  auto rng = std::make_shared<engine::Rng>(seed);
  auto picks = std::make_shared<std::vector<int32_t>>(size_t(sh.envs) * sh.agents);
  const int A = sh.actions;
  return [rng, picks, A](const engine::ObsBuffers& obs, std::span<const uint8_t>, std::span<float> probs) {
    engine::random_allowed_actions(*rng, obs.mask, A, *picks);
    std::fill(probs.begin(), probs.end(), 0.0f);
    for (size_t i = 0; i < picks->size(); ++i) probs[i * A + (*picks)[i]] = 1.0f;
  };
}

}  // namespace wire::learning
