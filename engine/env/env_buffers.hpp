// Storage for the buffers of Env and VecEnv, sized from their shapes: what
// tests, tools and a learner's rollout hold when they own the memory.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/env/env.hpp"
#include "engine/env/vec_env.hpp"

namespace wire::engine {

struct EnvStorage {
  explicit EnvStorage(const EnvShapes& sh, int n_envs = 1);

  std::vector<float> grid, vector, reward, cost;
  std::vector<uint8_t> mask;
  std::vector<uint8_t> terminated, truncated;  // n_envs
  std::vector<float> final_grid, final_vector, final_state;
  std::vector<uint8_t> final_mask;
  std::vector<int32_t> actions;  // n_envs x agents

  ObsBuffers obs() { return {grid, vector, mask}; }
  StepBuffers out() { return {reward, cost}; }
  VecBuffers vec() { return {obs(), out(), terminated, truncated, {final_grid, final_vector, final_mask}, final_state}; }
};

}  // namespace wire::engine
