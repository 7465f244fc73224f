#include "engine/env/vec_env.hpp"

#include "engine/base/rng.hpp"

namespace wire::engine {

VecEnv::VecEnv(const Scenario& s, const Layout& L, int n_envs, int threads, const EnvConfig& cfg)
    : episode_(n_envs, 0), threads_(std::max(1, std::min(threads, n_envs))) {
  for (int e = 0; e < n_envs; ++e) envs_.push_back(std::make_unique<Env>(s, L, cfg));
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

uint64_t VecEnv::episode_seed(uint64_t seed, int env, int episode) {
  Rng r(seed ^ (0x9E3779B97F4A7C15ull * static_cast<uint64_t>(env + 1)) ^
        (0xC2B2AE3D27D4EB4Full * static_cast<uint64_t>(episode + 1)));
  return r.next();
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
    for (int e; (e = next_.fetch_add(1)) < n_envs();) (*job)(e);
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
  if (pool_.empty()) {
    for (int e = 0; e < n_envs(); ++e) job(e);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    job_ = &job;
    next_.store(0);
    checked_out_ = 0;
    ++generation_;
  }
  start_.notify_all();
  for (int e; (e = next_.fetch_add(1)) < n_envs();) job(e);
  std::unique_lock<std::mutex> lock(mu_);
  finished_.wait(lock, [&] { return checked_out_ == static_cast<int>(pool_.size()); });
}

void VecEnv::reset(uint64_t seed, float* obs, uint8_t* masks) {
  seed_ = seed;
  std::fill(episode_.begin(), episode_.end(), 0);
  const size_t na = n_agents();
  const std::function<void(int)> job = [&](int e) {
    envs_[e]->reset(episode_seed(seed_, e, 0), obs + e * na * obs_size(), masks + e * na * n_actions());
  };
  run(job);
}

void VecEnv::step(const int32_t* actions, float* obs, uint8_t* masks, float* rewards, float* costs, uint8_t* dones) {
  const size_t na = n_agents();
  const std::function<void(int)> job = [&](int e) {
    Env& env = *envs_[e];
    float* o = obs + e * na * obs_size();
    uint8_t* m = masks + e * na * n_actions();
    env.step(actions + e * na, o, m, rewards + e * na, costs + e * na * kCostKinds, dones + e * na);
    if (env.done()) env.reset(episode_seed(seed_, e, ++episode_[e]), o, m);
  };
  run(job);
}

}  // namespace wire::engine
