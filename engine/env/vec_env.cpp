#include "engine/env/vec_env.hpp"

#include <algorithm>
#include <string>

#include "engine/base/rng.hpp"

namespace wire::engine {
namespace {

template <class T>
std::span<T> slice(std::span<T> s, int e, size_t per_env) {
  return s.subspan(static_cast<size_t>(e) * per_env, per_env);
}

ObsBuffers slice(const ObsBuffers& o, int e, const EnvShapes& sh) {
  const size_t na = sh.agents;
  return {slice(o.grid, e, na * sh.grid_size), slice(o.vector, e, na * sh.vector_size),
          slice(o.mask, e, na * sh.actions)};
}

template <class T>
void check_span(std::span<T> s, size_t expected, const char* call, const char* name) {
  check_size(s.size(), expected, call, name, "n_envs x the env's shape");
}

}  // namespace

VecEnv::VecEnv(ModelPtr model, int n_envs, int threads) : VecEnv(model, n_envs, threads, model->scenario.env) {}

VecEnv::VecEnv(ModelPtr model, int n_envs, int threads, const EnvConfig& cfg)
    : model_(std::move(model)), threads_(std::max(1, std::min(threads, n_envs))) {
  if (n_envs < 1) throw ShapeError("VecEnv: needs at least one environment, got " + std::to_string(n_envs));
  episode_.assign(n_envs, 0);
  info_.assign(n_envs, StepInfo{});
  finished_metrics_.resize(n_envs);
  ws_.resize(n_envs);
  errors_.resize(n_envs);
  for (int e = 0; e < n_envs; ++e) envs_.push_back(std::make_unique<Env>(model_, cfg));
  for (int t = 1; t < threads_; ++t) pool_.emplace_back([this] { worker(); });
}

VecEnv::~VecEnv() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    quit_ = true;
  }
  start_.notify_all();
  for (auto& t : pool_) t.join();
}

void VecEnv::worker() {
  uint64_t seen = 0;
  for (;;) {
    const std::function<void(int)>* job;
    {
      std::unique_lock<std::mutex> lock(mu_);
      start_.wait(lock, [&] { return quit_ || generation_ != seen; });
      if (quit_) return;
      seen = generation_;
      job = job_;
    }
    for (int e; (e = next_.fetch_add(1)) < n_envs();) {
      try {
        (*job)(e);
      } catch (...) {
        errors_[e] = std::current_exception();
      }
    }
    {
      // Every worker checks out of every generation, so the next one cannot
      // start while one still holds this job.
      std::lock_guard<std::mutex> lock(mu_);
      ++checked_out_;
    }
    finished_.notify_one();
  }
}

void VecEnv::run(const std::function<void(int)>& job) {
  std::fill(errors_.begin(), errors_.end(), nullptr);
  const auto guarded = [&](int e) {
    try {
      job(e);
    } catch (...) {
      errors_[e] = std::current_exception();
    }
  };
  if (pool_.empty()) {
    for (int e = 0; e < n_envs(); ++e) guarded(e);
  } else {
    {
      std::lock_guard<std::mutex> lock(mu_);
      job_ = &job;
      next_.store(0);
      checked_out_ = 0;
      ++generation_;
    }
    start_.notify_all();
    // The calling thread works too, and never leaves before the workers have
    // checked out: they hold a reference to `job`.
    for (int e; (e = next_.fetch_add(1)) < n_envs();) guarded(e);
    std::unique_lock<std::mutex> lock(mu_);
    finished_.wait(lock, [&] { return checked_out_ == static_cast<int>(pool_.size()); });
    job_ = nullptr;
  }
  for (const std::exception_ptr& err : errors_)
    if (err) std::rethrow_exception(err);
}

void VecEnv::check(const ObsBuffers& obs, const char* what) const {
  const EnvShapes& sh = shapes();
  const size_t ne = n_envs(), na = sh.agents;
  check_span(obs.grid, ne * na * sh.grid_size, what, "grid");
  check_span(obs.vector, ne * na * sh.vector_size, what, "vector");
  check_span(obs.mask, ne * na * sh.actions, what, "mask");
}

void VecEnv::check(const VecBuffers& b, const char* what) const {
  const EnvShapes& sh = shapes();
  const size_t ne = n_envs(), na = sh.agents;
  check(b.obs, what);
  check(b.final_obs, what);
  check_span(b.out.reward, ne * na, what, "reward");
  check_span(b.out.cost, ne * na * kCostKinds, what, "cost");
  check_span(b.terminated, ne, what, "terminated");
  check_span(b.truncated, ne, what, "truncated");
  if (!b.final_state.empty()) check_span(b.final_state, ne * sh.state_size, what, "final_state");
}

void VecEnv::reset(uint64_t seed, const ObsBuffers& obs) { reset(seed, obs, std::vector<int>(n_envs(), 0)); }

void VecEnv::reset(uint64_t seed, const ObsBuffers& obs, std::span<const int> first) {
  check(obs, "VecEnv::reset");
  check_span(first, n_envs(), "VecEnv::reset", "first");
  seed_ = seed;
  std::copy(first.begin(), first.end(), episode_.begin());
  std::fill(info_.begin(), info_.end(), StepInfo{});
  const std::function<void(int)> job = [&](int e) {
    envs_[e]->reset(episode_seed(seed_, e, episode_[e]), slice(obs, e, shapes()));
  };
  run(job);
}

template <class Step>
const std::vector<StepInfo>& VecEnv::step_all(const VecBuffers& b, const Step& step_env) {
  const EnvShapes& sh = shapes();
  const size_t na = sh.agents;
  const std::function<void(int)> job = [&](int e) {
    Env& env = *envs_[e];
    const ObsBuffers o = slice(b.obs, e, sh);
    const StepBuffers out{slice(b.out.reward, e, na), slice(b.out.cost, e, na * kCostKinds)};
    StepInfo& info = info_[e];
    info = step_env(e, env, o, out);
    b.terminated[e] = info.terminated;
    b.truncated[e] = info.truncated;
    if (!info.done()) return;
    // Gymnasium's vector envs: the finished episode's last observation aside,
    // then the next episode's first in its place.
    const ObsBuffers f = slice(b.final_obs, e, sh);
    std::copy(o.grid.begin(), o.grid.end(), f.grid.begin());
    std::copy(o.vector.begin(), o.vector.end(), f.vector.begin());
    std::copy(o.mask.begin(), o.mask.end(), f.mask.begin());
    if (!b.final_state.empty()) env.state(slice(b.final_state, e, sh.state_size), ws_[e]);
    finished_metrics_[e] = env.sim().metrics();
    env.reset(episode_seed(seed_, e, ++episode_[e]), o);
  };
  run(job);
  return info_;
}

const std::vector<StepInfo>& VecEnv::step(std::span<const int32_t> actions, const VecBuffers& b) {
  check_span(actions, static_cast<size_t>(n_envs()) * n_agents(), "VecEnv::step", "actions");
  check(b, "VecEnv::step");
  const size_t na = n_agents();
  return step_all(b, [&](int e, Env& env, const ObsBuffers& o, const StepBuffers& out) {
    return env.step(actions.subspan(e * na, na), o, out);
  });
}

const std::vector<StepInfo>& VecEnv::step_relaxed(std::span<const float> probs, const VecBuffers& b) {
  const size_t per = static_cast<size_t>(n_agents()) * n_actions();
  check_span(probs, n_envs() * per, "VecEnv::step_relaxed", "probs");
  check(b, "VecEnv::step_relaxed");
  return step_all(b, [&](int e, Env& env, const ObsBuffers& o, const StepBuffers& out) {
    return env.step_relaxed(probs.subspan(e * per, per), o, out);
  });
}

void VecEnv::state(std::span<float> out) {
  const size_t per = shapes().state_size;
  check_span(out, n_envs() * per, "VecEnv::state", "out");
  run([&](int e) { envs_[e]->state(slice(out, e, per), ws_[e]); });
}

void VecEnv::stacked_grids(std::span<float> out) {
  const size_t per = shapes().agents * shapes().grid_size;
  check_span(out, n_envs() * per, "VecEnv::stacked_grids", "out");
  run([&](int e) { envs_[e]->stacked_grids(slice(out, e, per), ws_[e]); });
}

void VecEnv::constraint_matrix(std::span<uint8_t> out) {
  const size_t per = static_cast<size_t>(shapes().agents) * shapes().grid * shapes().grid;
  check_span(out, n_envs() * per, "VecEnv::constraint_matrix", "out");
  run([&](int e) { envs_[e]->constraint_matrix(slice(out, e, per), ws_[e]); });
}

void VecEnv::graph_snapshot(std::span<float> out) {
  const size_t per = shapes().nodes * kNodeFeatures;
  check_span(out, n_envs() * per, "VecEnv::graph_snapshot", "out");
  run([&](int e) { envs_[e]->graph_snapshot(slice(out, e, per)); });
}

}  // namespace wire::engine
