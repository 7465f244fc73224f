// E environments stepped together on a thread pool, with automatic reset.
// Results do not depend on the thread count: each environment is stepped by
// one thread at a time from its own state, and seeds come from (seed, env,
// episode) alone.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "engine/env/env.hpp"

namespace wire::engine {

class VecEnv {
 public:
  VecEnv(const Scenario& s, const Layout& L, int n_envs, int threads, const EnvConfig& cfg = {});
  ~VecEnv();
  VecEnv(const VecEnv&) = delete;
  VecEnv& operator=(const VecEnv&) = delete;

  int n_envs() const { return static_cast<int>(envs_.size()); }
  int threads() const { return threads_; }
  const Env& env(int e) const { return *envs_[e]; }
  int n_agents() const { return envs_[0]->n_agents(); }
  int n_actions() const { return envs_[0]->n_actions(); }
  size_t obs_size() const { return envs_[0]->obs_size(); }

  // Buffers as Env's, with the environment as the outermost dimension.
  void reset(uint64_t seed, float* obs, uint8_t* masks);
  // Steps every environment. One whose episode ends reports done and its last
  // reward and costs, and its observation is already that of the next episode.
  void step(const int32_t* actions, float* obs, uint8_t* masks, float* rewards, float* costs, uint8_t* dones);
  // Episodes finished so far, per environment.
  const std::vector<int>& episodes() const { return episode_; }

  static uint64_t episode_seed(uint64_t seed, int env, int episode);

 private:
  void run(const std::function<void(int)>& job);
  void worker();

  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<int> episode_;
  uint64_t seed_ = 0;
  int threads_ = 1;
  // Pool: workers wait for a new generation, then take environments off a
  // shared counter until none is left.
  std::vector<std::thread> pool_;
  std::mutex mu_;
  std::condition_variable start_, finished_;
  const std::function<void(int)>* job_ = nullptr;
  uint64_t generation_ = 0;
  std::atomic<int> next_{0};
  int checked_out_ = 0;
  bool quit_ = false;
};

}  // namespace wire::engine
