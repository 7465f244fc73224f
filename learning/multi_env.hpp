// What a learner trains on: E environments of the same shape stepped
// together with relaxed (per-action probability) joint actions, automatic
// reset and final observations, as engine::VecEnv does. The warehouse
// (WarehouseEnv) and the MPE particle tasks (MpeSpread) sit behind it, so one
// trainer proves itself on MPE before it meets the warehouse. No LibTorch here.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/env/env.hpp"
#include "engine/env/env_buffers.hpp"
#include "engine/env/vec_env.hpp"

namespace wire::learning {

struct MultiEnvShapes {
  int envs = 0, agents = 0, actions = 0;
  int channels = 0, grid = 0;  // per agent a channels x grid x grid image (grid 0: none)
  size_t grid_size = 0;        // channels x grid x grid
  size_t vector_size = 0;      // per agent
  size_t state_size = 0;       // the critics' global state, per environment
  int cost_kinds = 0;          // per agent
  int episode_steps = 0;       // decision steps of an episode (the time limit)
  // Per-action features in the agents' vector parts (the warehouse's move
  // slots; none on MPE). The state starts with every agent's vector part.
  engine::MoveSlotLayout action_features;
};

// The engine's shape record for the same sizes (EnvStorage allocates from it).
inline engine::EnvShapes env_shapes(const MultiEnvShapes& s) {
  engine::EnvShapes e;
  e.agents = s.agents, e.actions = s.actions, e.grid = s.grid, e.channels = s.channels;
  e.grid_size = s.grid_size, e.vector_size = s.vector_size, e.state_size = s.state_size, e.cost_kinds = s.cost_kinds;
  return e;
}

class MultiEnv {
 public:
  virtual ~MultiEnv() = default;
  virtual const MultiEnvShapes& shapes() const = 0;
  virtual std::vector<std::string> cost_names() const = 0;
  // What an episode reports when it ends (metrics.csv columns), in order.
  virtual std::vector<std::string> episode_metric_names() const = 0;

  // Buffers as engine::VecEnv's, with the environment outermost.
  virtual void reset(uint64_t seed, const engine::ObsBuffers& obs) = 0;
  // probs: envs x agents x actions. Returns each environment's step info;
  // an environment whose episode ended has its next episode's first
  // observation in b.obs and the last one in b.final_obs / b.final_state.
  virtual const std::vector<engine::StepInfo>& step_relaxed(std::span<const float> probs,
                                                            const engine::VecBuffers& b) = 0;
  virtual void state(std::span<float> out) = 0;  // envs x state_size
  // The costs of the current state, envs x agents x cost_kinds: the c of
  // Safe-MADDPG's linear cost model c' = c + g'u.
  virtual void state_costs(std::span<float> out) = 0;
  // The metrics of the episode environment e finished in the last step
  // (valid only when that step ended it), episode_metric_names() order.
  virtual std::span<const double> finished_metrics(int e) const = 0;
  // A shaping potential phi per environment from the agents' vector parts
  // (envs x agents x vector_size): the trainer adds shaping x (gamma phi' -
  // phi) to the reward. None (0) unless the task defines one.
  virtual void potentials(std::span<const float> vectors, std::span<float> out) const {
    (void)vectors;
    std::fill(out.begin(), out.end(), 0.0f);
  }
  // Episodes finished so far, per environment (resume restores them).
  virtual const std::vector<int>& episodes() const = 0;
  virtual void set_episodes(const std::vector<int>& done) = 0;
};

}  // namespace wire::learning
