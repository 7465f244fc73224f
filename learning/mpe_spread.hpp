// MPE's cooperative navigation (simple_spread) in C++, with the rules of
// openai/multiagent-particle-envs (core.py, environment.py,
// scenarios/simple_spread.py): the external check that wire's learners learn.
//
// N agents (size 0.15, mass 1) and N landmarks uniform in [-1, 1]^2; each
// step an agent's 5-way action (no-op, +x, -x, +y, -y; relaxed: a probability
// vector p, force 5 * (p1 - p2, p3 - p4)), soft contact forces between agents
// (1e2 * logaddexp(0, -(d - d_min)/1e-3) * 1e-3 along the centre line), then
// v = 0.75 v + 0.1 F; x += 0.1 v. Every agent is paid the team reward, the
// sum over agents of -sum over landmarks of the closest agent's distance,
// -1 for each agent it touches, itself included (MPE's is_collision counts
// the agent itself: every published figure carries the -N per step).
// Observation: own velocity, own position, landmarks relative, other agents
// relative, the others' (silent, zero) communication; 25 steps, never
// terminated, always truncated.
//
// Cost: the number of other agents agent i touches. `own_landmark` is
// Safe-MADDPG's variant (Sheebaelhamd et al. 2021): agent i is paid
// -distance to landmark i only, with no collision term, and has one cost per
// other agent j, safe_distance_sq - d_ij^2 (their code's collision signal,
// the squared distance, against its margin 0.33): continuous, so a linear
// cost model can follow it, and <= 0 when the pair keeps apart.
#pragma once

#include <array>
#include <vector>

#include "engine/base/rng.hpp"
#include "learning/multi_env.hpp"

namespace wire::learning {

struct SpreadConfig {
  int agents = 3;
  int steps = 25;
  bool own_landmark = false;
  double safe_distance_sq = 0.33;  // own_landmark: the squared centre distance the costs keep pairs above (m^2)
};

class MpeSpread : public MultiEnv {
 public:
  // Episode k of environment e starts from engine::episode_seed(seed, e, k).
  MpeSpread(int n_envs, const SpreadConfig& cfg = {});

  const MultiEnvShapes& shapes() const override { return shapes_; }
  std::vector<std::string> cost_names() const override;
  // return: the sum over steps and agents of the agents' rewards (what
  // openai/maddpg prints); landmark_distance: the mean per step of the sum
  // over landmarks of the closest agent's distance; collisions: touching
  // pairs summed over steps; cost: the summed costs (touching counts), or
  // for own_landmark the number of pair constraints violated, summed.
  std::vector<std::string> episode_metric_names() const override {
    return {"return", "landmark_distance", "collisions", "cost"};
  }
  void reset(uint64_t seed, const engine::ObsBuffers& obs) override;
  const std::vector<engine::StepInfo>& step_relaxed(std::span<const float> probs,
                                                    const engine::VecBuffers& b) override;
  void state(std::span<float> out) override;
  std::span<const double> finished_metrics(int e) const override { return finished_[e]; }
  void state_costs(std::span<float> out) override;
  const std::vector<int>& episodes() const override { return episode_; }
  void set_episodes(const std::vector<int>& done) override;

  // One-hot discrete actions (envs x agents), for the random baseline.
  const std::vector<engine::StepInfo>& step(std::span<const int32_t> actions, const engine::VecBuffers& b);

  static constexpr double kSize = 0.15, kDt = 0.1, kDamping = 0.25, kContactForce = 1e2,
                          kContactMargin = 1e-3, kSensitivity = 5.0;

  // Positions and velocities of environment e (tests).
  struct World {
    std::vector<std::array<double, 2>> agent_pos, agent_vel, landmark;
  };
  const World& world(int e) const { return worlds_[e]; }
  World& world(int e) { return worlds_[e]; }

 private:
  void start_episode(int e);
  void physics(World& w, const float* probs);
  void observe(int e, float* vec, uint8_t* mask) const;
  double agent_reward(const World& w, int i) const;
  void agent_costs(const World& w, int i, float* out) const;  // cost_kinds values
  int touching(const World& w, int i, double margin) const;  // other agents nearer than 2 kSize + margin

  SpreadConfig cfg_;
  MultiEnvShapes shapes_;
  uint64_t seed_ = 0;
  std::vector<World> worlds_;
  std::vector<int> step_, episode_;
  std::vector<std::array<double, 4>> acc_;  // this episode's metrics so far
  std::vector<std::vector<double>> finished_;
  std::vector<engine::StepInfo> info_;
  std::vector<float> onehot_;
  std::vector<uint8_t> scratch_mask_;  // masks nobody asked for
  std::vector<std::array<double, 2>> force_;  // physics' scratch, one per agent
};

}  // namespace wire::learning
