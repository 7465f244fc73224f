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
  shapes_.action_features = vec_.env(0).move_slots();
  first_.assign(n_envs, 0);
  last_cost_.assign(size_t(n_envs) * s.agents * s.cost_kinds, 0.0f);
  finished_.resize(n_envs);
}

std::vector<std::string> WarehouseEnv::episode_metric_names() const {
  std::vector<std::string> names;
  for (const auto& [name, v] : engine::metric_list(engine::EpisodeMetrics{})) names.push_back(name);
  return names;
}

void WarehouseEnv::reset(uint64_t seed, const engine::ObsBuffers& obs) {
  vec_.reset(seed, obs, first_);
  std::fill(last_cost_.begin(), last_cost_.end(), 0.0f);
}

const std::vector<engine::StepInfo>& WarehouseEnv::step_relaxed(std::span<const float> probs,
                                                               const engine::VecBuffers& b) {
  const auto& info = vec_.step_relaxed(probs, b);
  const size_t per = size_t(shapes_.agents) * shapes_.cost_kinds;
  for (int e = 0; e < shapes_.envs; ++e)
    for (size_t k = 0; k < per; ++k) last_cost_[e * per + k] = info[e].done() ? 0.0f : b.out.cost[e * per + k];
  return info;
}

void WarehouseEnv::potentials(std::span<const float> vectors, std::span<float> out) const {
  const size_t per_env = static_cast<size_t>(shapes_.agents) * shapes_.vector_size;
  for (int e = 0; e < shapes_.envs; ++e)
    out[e] = static_cast<float>(vec_.env(e).shaping_potential(vectors.subspan(e * per_env, per_env)));
}

void WarehouseEnv::state_costs(std::span<float> out) {
  engine::check_size(out.size(), last_cost_.size(), "WarehouseEnv::state_costs", "out", "envs x agents x cost kinds");
  std::copy(last_cost_.begin(), last_cost_.end(), out.begin());
}

std::span<const double> WarehouseEnv::finished_metrics(int e) const {
  finished_[e].clear();
  for (const auto& [name, v] : engine::metric_list(vec_.finished_metrics(e))) finished_[e].push_back(v);
  return finished_[e];
}

std::vector<std::string> WarehouseEnv::cost_names() const {
  std::vector<std::string> names;
  for (int k = 0; k < engine::kCostKinds; ++k) names.push_back(engine::cost_name(k));
  return names;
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
