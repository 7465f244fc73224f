// MADDPG (Lowe et al. 2017) for masked discrete actions: per-agent actors
// (a small CNN over the agent's grid joined with an MLP over its vector part,
// giving logits; masked actions at -inf), Gumbel-softmax relaxed actions for
// the centralised critics Q_i(S, a_1..a_N), target networks with soft
// updates, Adam, gradient-norm clipping; optionally one actor and one critic
// shared by all agents (agent id one-hot). LibTorch lives behind this header.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "learning/multi_env.hpp"
#include "learning/replay.hpp"
#include "learning/train_config.hpp"

namespace wire::learning {

struct UpdateStats {
  double critic_loss = 0, actor_loss = 0, entropy = 0;  // means over agents
};

// Random-action transitions for Safe-MADDPG's cost models: the state, the
// joint action taken, every agent's costs before and after.
struct CostSamples {
  int n = 0;
  std::vector<float> state, action, cost, next_cost;  // n x S, n x N x A, n x N x K, n x N x K
};

class Maddpg {
 public:
  // `cost_models`: Safe-MADDPG's g_ik(S), one small MLP per agent and cost
  // kind over the joint action (c' ~ c + g'u), saved with the networks.
  Maddpg(const MultiEnvShapes& shapes, const TrainConfig& cfg, uint64_t seed, bool cost_models = false);
  ~Maddpg();
  Maddpg(const Maddpg&) = delete;
  Maddpg& operator=(const Maddpg&) = delete;

  // Joint relaxed actions (envs x agents x actions) for the observations:
  // a Gumbel-softmax sample when exploring, else the one-hot argmax of the
  // allowed actions.
  void act(const engine::ObsBuffers& obs, bool explore, std::span<float> probs);
  // One gradient step of every critic and actor on the batch, then the soft
  // target updates.
  UpdateStats update(const ReplayBatch& batch);

  // Fits the cost models to the samples (MSE of c + g'u against c', Adam,
  // minibatches of 256); returns each epoch's mean loss.
  std::vector<double> pretrain_cost_models(const CostSamples& s, int epochs, double lr, engine::Rng& rng);
  // g for every environment: envs x (N x K) x (N x A), from states envs x S.
  void cost_sensitivities(std::span<const float> state, std::span<float> g);
  bool has_cost_models() const;

  // Networks, targets, optimisers and the noise generator, as bytes.
  std::string save() const;
  void load(const std::string& bytes);  // throws std::runtime_error on another shape

  int64_t parameter_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wire::learning
