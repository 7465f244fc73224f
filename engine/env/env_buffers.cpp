#include "engine/env/env_buffers.hpp"

namespace wire::engine {

EnvStorage::EnvStorage(const EnvShapes& sh, int n_envs) {
  const size_t ne = static_cast<size_t>(n_envs), na = ne * sh.agents;
  grid.resize(na * sh.grid_size);
  vector.resize(na * sh.vector_size);
  mask.resize(na * sh.actions);
  reward.resize(na);
  cost.resize(na * sh.cost_kinds);
  terminated.resize(ne);
  truncated.resize(ne);
  final_grid.resize(grid.size());
  final_vector.resize(vector.size());
  final_mask.resize(mask.size());
  final_state.resize(ne * sh.state_size);
  actions.resize(na);
}

}  // namespace wire::engine
