// E environments stepped together on a thread pool, with automatic reset.
// Results do not depend on the thread count: each environment is stepped by
// one thread at a time from its own state, and seeds come from (seed, env,
// episode) alone (episode_seed), so environment 0 replays `wire simulate`'s
// episodes. All environments share one Model.
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "engine/env/env.hpp"

namespace wire::engine {

// Buffers of a VecEnv step: Env's, with the environment as the outermost
// dimension. An environment whose episode ended this step has its next
// episode's first observation in `obs` and the observation the finished
// episode ended on in its slice of `final_obs` (and of `final_state`, when
// given; empty spans are not written). Other slices of the final buffers are
// left as they were.
struct VecBuffers {
  ObsBuffers obs;
  StepBuffers out;
  std::span<uint8_t> terminated;  // n_envs
  std::span<uint8_t> truncated;   // n_envs
  ObsBuffers final_obs;
  std::span<float> final_state;   // n_envs x state_size, optional
};

class VecEnv {
 public:
  // Every environment observes as the scenario's `env:` section says (or `cfg`).
  VecEnv(ModelPtr model, int n_envs, int threads);
  VecEnv(ModelPtr model, int n_envs, int threads, const EnvConfig& cfg);
  ~VecEnv();
  VecEnv(const VecEnv&) = delete;
  VecEnv& operator=(const VecEnv&) = delete;

  int n_envs() const { return static_cast<int>(envs_.size()); }
  int threads() const { return threads_; }
  const Env& env(int e) const { return *envs_[e]; }
  const EnvShapes& shapes() const { return envs_[0]->shapes(); }  // per environment
  int n_agents() const { return shapes().agents; }
  int n_actions() const { return shapes().actions; }

  // Every span is checked against n_envs x shapes(); a wrong size throws
  // ShapeError before any environment moves. An exception inside an
  // environment (on any thread) reaches the caller once every environment of
  // the call is done; the pool stays usable.
  void reset(uint64_t seed, const ObsBuffers& obs);
  // Reset with environment e starting its episode first[e] (a resumed run
  // continues the seed sequence where it stopped).
  void reset(uint64_t seed, const ObsBuffers& obs, std::span<const int> first);
  const std::vector<StepInfo>& step(std::span<const int32_t> actions, const VecBuffers& b);
  const std::vector<StepInfo>& step_relaxed(std::span<const float> probs, const VecBuffers& b);

  // Batched read-only views (environment-major), computed on the pool.
  void state(std::span<float> out);                // n_envs x state_size
  void stacked_grids(std::span<float> out);        // n_envs x agents x grid_size
  void constraint_matrix(std::span<uint8_t> out);  // n_envs x agents x n x n
  void graph_snapshot(std::span<float> out);       // n_envs x nodes x kNodeFeatures

  // Episodes finished so far, per environment.
  const std::vector<int>& episodes() const { return episode_; }
  // The step info of the last step, per environment.
  const std::vector<StepInfo>& last_info() const { return info_; }
  // The metrics of the episode environment e finished in the last step
  // (valid only when that step ended it).
  const EpisodeMetrics& finished_metrics(int e) const { return finished_metrics_[e]; }

 private:
  void check(const ObsBuffers& obs, const char* what) const;
  void check(const VecBuffers& b, const char* what) const;
  template <class Step>
  const std::vector<StepInfo>& step_all(const VecBuffers& b, const Step& step_env);
  // Runs job(e) for every environment; rethrows the first exception (lowest e).
  void run(const std::function<void(int)>& job);
  void worker();

  ModelPtr model_;
  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<EnvWorkspace> ws_;  // one per environment, for the batched views
  std::vector<int> episode_;
  std::vector<StepInfo> info_;
  std::vector<EpisodeMetrics> finished_metrics_;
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
  std::vector<std::exception_ptr> errors_;  // per environment, this call
};

}  // namespace wire::engine
