// The warehouse behind the learners' interface: an engine::VecEnv, its
// costs (safe distance, time, resource) and the episode metrics of `wire
// simulate` (reward R first: it picks the `best` checkpoint).
#pragma once

#include <memory>

#include "engine/env/vec_env.hpp"
#include "engine/policy/policy.hpp"
#include "learning/evaluate.hpp"
#include "learning/multi_env.hpp"

namespace wire::learning {

class WarehouseEnv : public MultiEnv {
 public:
  WarehouseEnv(engine::ModelPtr model, int n_envs, int threads);

  const MultiEnvShapes& shapes() const override { return shapes_; }
  std::vector<std::string> cost_names() const override;
  std::vector<std::string> episode_metric_names() const override;
  void reset(uint64_t seed, const engine::ObsBuffers& obs) override;
  const std::vector<engine::StepInfo>& step_relaxed(std::span<const float> probs,
                                                    const engine::VecBuffers& b) override;
  // The costs the last step earned (0 at an episode's start): the
  // warehouse's costs count events of a step, not a function of the state.
  void state_costs(std::span<float> out) override;
  void state(std::span<float> out) override { vec_.state(out); }
  // engine::Env::shaping_potential: minus each responder's path distance to its nearest open incident.
  void potentials(std::span<const float> vectors, std::span<float> out) const override;
  std::span<const double> finished_metrics(int e) const override;
  const std::vector<int>& episodes() const override { return vec_.episodes(); }
  void set_episodes(const std::vector<int>& done) override { first_ = done; }

  engine::VecEnv& vec() { return vec_; }
  // A heuristic (idle, greedy, assign) acting through the env's actions:
  // what it would do in each environment's simulation, encoded one-hot.
  PolicyFn heuristic(engine::PolicyKind kind);

 private:
  engine::VecEnv vec_;
  MultiEnvShapes shapes_;
  std::vector<int> first_;
  std::vector<float> last_cost_;
  mutable std::vector<std::vector<double>> finished_;
};

}  // namespace wire::learning
