#include "learning/warehouse_env.hpp"

#include <cmath>

namespace wire::learning {

WarehouseEnv::WarehouseEnv(engine::ModelPtr model, int n_envs, int threads) : vec_(std::move(model), n_envs, threads) {
  const engine::EnvShapes& s = vec_.shapes();
  shapes_.envs = n_envs;
  shapes_.agents = s.agents;
  shapes_.actions = s.actions;
  shapes_.channels = s.channels;
  shapes_.grid = s.grid;
  shapes_.grid_size = s.grid_size;
  shapes_.vector_size = s.vector_size;
  shapes_.state_size = s.state_size;
  shapes_.cost_kinds = s.cost_kinds;
  const auto& ep = vec_.env(0).model()->scenario.episode;
  shapes_.episode_steps = int(std::ceil(ep.duration / ep.decision_interval));
  first_.assign(n_envs, 0);
  finished_.resize(n_envs);
}

std::vector<std::string> WarehouseEnv::episode_metric_names() const {
  std::vector<std::string> names;
  for (const auto& [name, v] : engine::metric_list(engine::EpisodeMetrics{})) names.push_back(name);
  return names;
}

void WarehouseEnv::reset(uint64_t seed, const engine::ObsBuffers& obs) { vec_.reset(seed, obs, first_); }

std::span<const double> WarehouseEnv::finished_metrics(int e) const {
  finished_[e].clear();
  for (const auto& [name, v] : engine::metric_list(vec_.finished_metrics(e))) finished_[e].push_back(v);
  return finished_[e];
}

PolicyFn WarehouseEnv::heuristic(engine::PolicyKind kind) {
  auto policies = std::make_shared<std::vector<engine::HeuristicPolicy>>(shapes_.envs, engine::HeuristicPolicy(kind));
  const int A = shapes_.actions, N = shapes_.agents;
  return [this, policies, A, N](const engine::ObsBuffers&, std::span<const uint8_t> starting, std::span<float> probs) {
    std::fill(probs.begin(), probs.end(), 0.0f);
    for (int e = 0; e < shapes_.envs; ++e) {
      engine::HeuristicPolicy& p = (*policies)[e];
      if (starting[e]) p.reset();
      const engine::Env& env = vec_.env(e);
      const auto acts = p.act(env.sim());
      for (int i = 0; i < N; ++i) probs[(size_t(e) * N + i) * A + env.action_index(i, acts[i])] = 1.0f;
    }
  };
}

}  // namespace wire::learning
