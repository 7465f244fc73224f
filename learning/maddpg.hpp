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

class Maddpg {
 public:
  Maddpg(const MultiEnvShapes& shapes, const TrainConfig& cfg, uint64_t seed);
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

  // Networks, targets, optimisers and the noise generator, as bytes.
  std::string save() const;
  void load(const std::string& bytes);  // throws std::runtime_error on another shape

  int64_t parameter_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wire::learning
