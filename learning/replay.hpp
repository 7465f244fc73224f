// Experience replay preallocated from the env's shapes. Each environment has
// its own ring of rows; a row holds one observation (grid, vector, mask,
// state) and, once the step is taken, the joint relaxed action, rewards and
// costs. A transition's next observation is the following row, so every
// observation is stored once; at an episode end the final observation gets a
// row of its own (no action, never sampled) before the next episode's first.
// Grid channels are stored as uint8, v -> round(255 v): the 0/1 channels
// exactly, the fire channel's heating to 1/255. No LibTorch here: batches are
// plain buffers the trainer wraps as tensors.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <span>
#include <vector>

#include "engine/base/rng.hpp"
#include "learning/multi_env.hpp"

namespace wire::learning {

// A sampled batch, batch-major; masks 1 = allowed.
struct ReplayBatch {
  int size = 0;
  std::vector<float> grid, vector, state, action, reward, cost, next_grid, next_vector, next_state;
  std::vector<uint8_t> mask, next_mask;
  std::vector<float> not_done;  // 0 where the transition ended the episode in a terminal state
};

class Replay {
 public:
  // `capacity`: rows in all, shared evenly by the environments.
  Replay(const MultiEnvShapes& shapes, size_t capacity);

  size_t bytes_per_row() const { return row_bytes(sh_); }
  static size_t row_bytes(const MultiEnvShapes& shapes);
  size_t capacity() const { return rows_ * envs_; }
  size_t size() const { return stored_; }  // transitions that can be sampled

  // The first observations after reset (b.obs of reset) and their states.
  void start(const engine::ObsBuffers& obs, std::span<const float> state);
  // The step just taken from the pending observations: its relaxed actions
  // (envs x agents x actions), then the step's buffers and the states of the
  // new observations (and b.final_state, required, for ended episodes).
  void add(std::span<const float> actions, const engine::VecBuffers& b, std::span<const float> state);

  // Ends every environment's episode at its pending observation (it becomes
  // a final row): a resumed run restarts the episodes it stopped in, and
  // start() then writes their first observations.
  void cut_episodes();

  // `batch` transitions drawn uniformly (with replacement) into `out`.
  void sample(engine::Rng& rng, int batch, ReplayBatch& out) const;

  void save(std::ostream& out) const;
  void load(std::istream& in);  // throws std::runtime_error on a mismatch

 private:
  enum Flags : uint8_t { kHasAction = 1, kTerminated = 2 };
  size_t row(int e, size_t r) const { return size_t(e) * rows_ + r; }
  void write_obs(int e, const engine::ObsBuffers& obs, std::span<const float> state, size_t env_slot);
  void advance(int e);

  MultiEnvShapes sh_;
  size_t envs_ = 0, rows_ = 0;
  size_t grid_n_ = 0, vec_n_ = 0, mask_n_ = 0, act_n_ = 0, cost_n_ = 0;
  std::vector<uint8_t> grid_, mask_, flags_;
  std::vector<float> vector_, state_, action_, reward_, cost_;
  std::vector<size_t> head_, filled_;
  size_t stored_ = 0;
};

}  // namespace wire::learning
