// A trained run's policy, loaded from its checkpoint for a scenario: what
// `wire eval`, `wire simulate --policy RUN` and `wire render --policy RUN`
// act with. Refuses (CheckpointError, one line) a run of another scenario,
// shape or algorithm.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/env/env.hpp"
#include "engine/env/env_buffers.hpp"
#include "learning/checkpoint.hpp"
#include "learning/maddpg.hpp"
#include "learning/trainer.hpp"
#include "render/episode_render.hpp"

namespace wire::tools {

struct TrainedPolicy {
  learning::CheckpointMeta meta;
  learning::TrainConfig cfg;
  bool safe = false;                   // Safe-MADDPG: acts through its safety layer
  std::unique_ptr<learning::Maddpg> agent;
  learning::SafetyLayerRunner layer;   // limits and rho from the run's config
};

// RUN/CHECKPOINT for an env of `shapes` (any number of environments) whose
// digest is `digest`.
TrainedPolicy load_trained_policy(const std::string& run, const std::string& checkpoint,
                                  const learning::MultiEnvShapes& shapes, const std::string& digest);
// The same from a checkpoint already read from `path` (a `last` holds the
// whole replay: read it once).
TrainedPolicy load_trained_policy(const learning::Checkpoint& ck, const std::string& path,
                                  const learning::MultiEnvShapes& shapes, const std::string& digest);

// True when `policy` names a run directory rather than a heuristic.
bool is_run_directory(const std::string& policy);
// --policy's check: idle, greedy, assign, or a run directory of wire train.
std::string check_policy_name(const std::string& policy);  // "" or the message (CLI11's validator form)

// The trained policy acting greedily on one warehouse episode at a time,
// through an Env of the scenario: for simulate and render.
class TrainedDriver : public render::EpisodeDriver {
 public:
  TrainedDriver(engine::ModelPtr model, const std::string& run, const std::string& digest);
  void reset(uint64_t seed);
  const engine::Simulation& sim() const override { return env_.sim(); }
  void step(engine::FnRef<void()> each_physics_step) override;
  std::string name() const override { return name_; }
  int interventions() const { return policy_.layer.interventions.empty() ? 0 : policy_.layer.interventions[0]; }

 private:
  engine::Env env_;
  learning::MultiEnvShapes shapes_;
  engine::EnvStorage buf_;
  TrainedPolicy policy_;
  std::vector<float> probs_, state_;
  std::string name_;
};

}  // namespace wire::tools
