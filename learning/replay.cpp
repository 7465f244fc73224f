#include "learning/replay.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

namespace wire::learning {
namespace {

// Rows [0, n) of environment e's ring of one field (`per` values a row).
template <class T>
void put(std::ostream& out, const std::vector<T>& v, size_t e, size_t rows, size_t n, size_t per) {
  out.write(reinterpret_cast<const char*>(v.data() + (e * rows) * per), std::streamsize(n * per * sizeof(T)));
}
template <class T>
void get(std::istream& in, std::vector<T>& v, size_t e, size_t rows, size_t n, size_t per) {
  in.read(reinterpret_cast<char*>(v.data() + (e * rows) * per), std::streamsize(n * per * sizeof(T)));
}
template <class T>
void put(std::ostream& out, const std::vector<T>& v) {
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
}
template <class T>
void get(std::istream& in, std::vector<T>& v) {
  in.read(reinterpret_cast<char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
}

}  // namespace

Replay::Replay(const MultiEnvShapes& sh, size_t capacity) : sh_(sh), envs_(sh.envs) {
  if (envs_ < 1) throw engine::ShapeError("Replay: no environments");
  rows_ = capacity / envs_;
  if (rows_ < 3) throw engine::ShapeError("Replay: capacity " + std::to_string(capacity) +
                                          " leaves fewer than 3 rows per environment");
  const size_t na = sh.agents;
  grid_n_ = na * sh.grid_size;
  vec_n_ = na * sh.vector_size;
  mask_n_ = na * sh.actions;
  act_n_ = na * sh.actions;
  cost_n_ = na * sh.cost_kinds;
  const size_t n = envs_ * rows_;
  grid_.assign(n * grid_n_, 0);
  vector_.assign(n * vec_n_, 0.0f);
  mask_.assign(n * mask_n_, 0);
  state_.assign(n * sh.state_size, 0.0f);
  action_.assign(n * act_n_, 0.0f);
  reward_.assign(n * na, 0.0f);
  cost_.assign(n * cost_n_, 0.0f);
  flags_.assign(n, 0);
  head_.assign(envs_, 0);
  filled_.assign(envs_, 0);
}

size_t Replay::row_bytes(const MultiEnvShapes& s) {
  const size_t na = s.agents;
  return na * (s.grid_size + s.actions) + 1 +
         sizeof(float) * (na * (s.vector_size + s.actions + 1 + s.cost_kinds) + s.state_size);
}


void Replay::write_obs(int e, const engine::ObsBuffers& obs, std::span<const float> state, size_t env_slot) {
  const size_t r = row(e, head_[e]);
  const float* g = obs.grid.data() + env_slot * grid_n_;
  for (size_t k = 0; k < grid_n_; ++k)
    grid_[r * grid_n_ + k] = uint8_t(std::lround(std::clamp(g[k], 0.0f, 1.0f) * 255.0f));
  std::copy_n(obs.vector.data() + env_slot * vec_n_, vec_n_, vector_.data() + r * vec_n_);
  std::copy_n(obs.mask.data() + env_slot * mask_n_, mask_n_, mask_.data() + r * mask_n_);
  std::copy_n(state.data() + env_slot * sh_.state_size, sh_.state_size, state_.data() + r * sh_.state_size);
  if (flags_[r] & kHasAction) --stored_;  // the oldest transition makes room
  flags_[r] = 0;
}

void Replay::advance(int e) {
  head_[e] = (head_[e] + 1) % rows_;
  filled_[e] = std::min(filled_[e] + 1, rows_);
}

void Replay::start(const engine::ObsBuffers& obs, std::span<const float> state) {
  engine::check_size(state.size(), envs_ * sh_.state_size, "Replay::start", "state", "envs x state");
  for (size_t e = 0; e < envs_; ++e) {
    write_obs(int(e), obs, state, e);
    filled_[e] = std::max<size_t>(filled_[e], head_[e] + 1);
  }
}

void Replay::add(std::span<const float> actions, const engine::VecBuffers& b, std::span<const float> state) {
  engine::check_size(actions.size(), envs_ * act_n_, "Replay::add", "actions", "envs x agents x actions");
  engine::check_size(state.size(), envs_ * sh_.state_size, "Replay::add", "state", "envs x state");
  const size_t na = sh_.agents;
  for (size_t e = 0; e < envs_; ++e) {
    const size_t r = row(int(e), head_[e]);
    std::copy_n(actions.data() + e * act_n_, act_n_, action_.data() + r * act_n_);
    std::copy_n(b.out.reward.data() + e * na, na, reward_.data() + r * na);
    std::copy_n(b.out.cost.data() + e * cost_n_, cost_n_, cost_.data() + r * cost_n_);
    flags_[r] = kHasAction | (b.terminated[e] ? kTerminated : 0);
    ++stored_;
    advance(int(e));
    if (b.terminated[e] || b.truncated[e]) {
      // The final observation: the next row of this transition, never a
      // transition of its own.
      write_obs(int(e), b.final_obs, b.final_state, e);
      advance(int(e));
    }
    write_obs(int(e), b.obs, state, e);
  }
}

void Replay::cut_episodes() {
  for (size_t e = 0; e < envs_; ++e) advance(int(e));
}

void Replay::sample(engine::Rng& rng, int batch, ReplayBatch& out) const {
  if (stored_ == 0) throw std::logic_error("Replay::sample: nothing stored yet");
  const size_t na = sh_.agents, ss = sh_.state_size;
  out.size = batch;
  out.grid.resize(batch * grid_n_), out.next_grid.resize(batch * grid_n_);
  out.vector.resize(batch * vec_n_), out.next_vector.resize(batch * vec_n_);
  out.mask.resize(batch * mask_n_), out.next_mask.resize(batch * mask_n_);
  out.state.resize(batch * ss), out.next_state.resize(batch * ss);
  out.action.resize(batch * act_n_);
  out.reward.resize(batch * na);
  out.cost.resize(batch * cost_n_);
  out.not_done.resize(batch);
  for (int k = 0; k < batch; ++k) {
    size_t e, r;
    do {
      e = size_t(rng.uniform_int(0, int64_t(envs_) - 1));
      r = filled_[e] ? size_t(rng.uniform_int(0, int64_t(filled_[e]) - 1)) : 0;
    } while (!(flags_[row(int(e), r)] & kHasAction));
    const size_t a = row(int(e), r), n = row(int(e), (r + 1) % rows_);
    for (size_t i = 0; i < grid_n_; ++i) {
      out.grid[k * grid_n_ + i] = grid_[a * grid_n_ + i] * (1.0f / 255.0f);
      out.next_grid[k * grid_n_ + i] = grid_[n * grid_n_ + i] * (1.0f / 255.0f);
    }
    std::copy_n(vector_.data() + a * vec_n_, vec_n_, out.vector.data() + k * vec_n_);
    std::copy_n(vector_.data() + n * vec_n_, vec_n_, out.next_vector.data() + k * vec_n_);
    std::copy_n(mask_.data() + a * mask_n_, mask_n_, out.mask.data() + k * mask_n_);
    std::copy_n(mask_.data() + n * mask_n_, mask_n_, out.next_mask.data() + k * mask_n_);
    std::copy_n(state_.data() + a * ss, ss, out.state.data() + k * ss);
    std::copy_n(state_.data() + n * ss, ss, out.next_state.data() + k * ss);
    std::copy_n(action_.data() + a * act_n_, act_n_, out.action.data() + k * act_n_);
    std::copy_n(reward_.data() + a * na, na, out.reward.data() + k * na);
    std::copy_n(cost_.data() + a * cost_n_, cost_n_, out.cost.data() + k * cost_n_);
    out.not_done[k] = (flags_[a] & kTerminated) ? 0.0f : 1.0f;
  }
}

void Replay::save(std::ostream& out) const {
  const uint64_t header[4] = {envs_, rows_, bytes_per_row(), stored_};
  out.write(reinterpret_cast<const char*>(header), sizeof header);
  put(out, head_), put(out, filled_);
  // Only the rows written so far: a young replay saves small.
  const size_t na = sh_.agents;
  for (size_t e = 0; e < envs_; ++e) {
    const size_t n = filled_[e];
    put(out, flags_, e, rows_, n, 1), put(out, grid_, e, rows_, n, grid_n_), put(out, vector_, e, rows_, n, vec_n_);
    put(out, mask_, e, rows_, n, mask_n_), put(out, state_, e, rows_, n, sh_.state_size);
    put(out, action_, e, rows_, n, act_n_), put(out, reward_, e, rows_, n, na), put(out, cost_, e, rows_, n, cost_n_);
  }
}

void Replay::load(std::istream& in) {
  uint64_t header[4] = {};
  in.read(reinterpret_cast<char*>(header), sizeof header);
  if (!in || header[0] != envs_ || header[1] != rows_ || header[2] != bytes_per_row())
    throw std::runtime_error("replay of another shape (environments, rows or row size differ)");
  stored_ = header[3];
  get(in, head_), get(in, filled_);
  const size_t na = sh_.agents;
  for (size_t e = 0; e < envs_; ++e) {
    const size_t n = filled_[e];
    if (!in || n > rows_ || head_[e] >= rows_) throw std::runtime_error("replay cut short or corrupted");
    get(in, flags_, e, rows_, n, 1), get(in, grid_, e, rows_, n, grid_n_), get(in, vector_, e, rows_, n, vec_n_);
    get(in, mask_, e, rows_, n, mask_n_), get(in, state_, e, rows_, n, sh_.state_size);
    get(in, action_, e, rows_, n, act_n_), get(in, reward_, e, rows_, n, na), get(in, cost_, e, rows_, n, cost_n_);
  }
  if (!in) throw std::runtime_error("replay cut short");
}

}  // namespace wire::learning
