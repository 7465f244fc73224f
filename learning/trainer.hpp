// A training run over a MultiEnv: the loop of act, step, store, update; the
// run directory (config.yaml, metrics.csv, checkpoints best and last); and
// resume, which continues from `last` bit for bit as an uninterrupted run
// (for the same thread count). LibTorch stays behind Maddpg.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "learning/checkpoint.hpp"
#include "learning/multi_env.hpp"
#include "learning/train_config.hpp"

namespace wire::learning {

struct TrainSpec {
  std::string env_id;      // "mpe:spread" or the scenario's path
  std::string env_digest;  // what a checkpoint must match to be loaded here
  Algo algo = Algo::maddpg;
  TrainConfig cfg;
  std::string config_file;  // where cfg came from ("" for the defaults), for errors
  uint64_t seed = 0;
  int episodes = 1000;     // in all, over every environment
  std::string out_dir;
  bool resume = false;
  std::string version;     // wire's, into the metadata
};

struct TrainStatus {
  int episodes_done = 0, episodes_total = 0;
  int64_t env_steps = 0, updates = 0;
  double env_steps_per_s = 0, updates_per_s = 0;
  std::vector<double> recent;  // means of the env's episode metrics over the last 100 episodes
};

class Maddpg;

// Safe-MADDPG's safety layer over every environment's joint relaxed action
// (in place): the cost models' g at the states, the env's current costs, the
// QP per environment; counts interventions and infeasible steps per environment.
struct SafetyLayerRunner {
  std::vector<double> limits;  // C_k
  double rho = 1000;           // 0: hard
  std::vector<int> interventions, infeasible;
  std::vector<float> costs, g;  // scratch
  void apply(MultiEnv& env, Maddpg& agent, std::span<const uint8_t> mask, std::span<const float> state,
             std::span<float> probs);
  // With the current costs given (envs x agents x cost kinds).
  void apply(const MultiEnvShapes& shapes, Maddpg& agent, std::span<const uint8_t> mask, std::span<const float> state,
             std::span<const float> costs, std::span<float> probs);
};
// The config's cost limits for the env (0 for every kind when not given);
// an engine::InputError naming the config file when their number is wrong.
std::vector<double> cost_limits_for(const TrainConfig& cfg, const MultiEnvShapes& shapes, const std::string& config_file);

class Trainer {
 public:
  // Resuming reads out_dir/last (a CheckpointError when absent or foreign).
  Trainer(MultiEnv& env, TrainSpec spec);
  ~Trainer();

  // Trains until spec.episodes are done (true) or `stop` returns true (false;
  // the episodes running finish first, then `last` is written). `progress`
  // is called after every environment step.
  bool run(const std::function<bool()>& stop, const std::function<void(const TrainStatus&)>& progress);

  const std::vector<std::string>& columns() const { return columns_; }
  int episodes_done() const;
  size_t replay_row_bytes() const;
  // Safe-MADDPG: the cost models' pretraining loss per epoch (empty before, or when resumed).
  const std::vector<double>& cost_model_losses() const { return cost_losses_; }
  size_t replay_capacity() const;

 private:
  struct State;
  void write_checkpoint_files(bool best);
  void pretrain_cost_models();
  void write_metrics() const;
  CheckpointMeta meta(const char* kind) const;

  MultiEnv& env_;
  TrainSpec spec_;
  std::vector<std::string> columns_;
  std::unique_ptr<State> st_;
  std::vector<double> cost_losses_;
};

}  // namespace wire::learning
