// Policies run side by side on the same episodes of a MultiEnv: a trained
// learner, the random baseline, and (for the warehouse) the heuristics.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "engine/base/rng.hpp"
#include "learning/multi_env.hpp"

namespace wire::learning {

// Joint relaxed actions (envs x agents x actions) for the observations;
// `starting[e]` is 1 on the first step of environment e's episode.
using PolicyFn =
    std::function<void(const engine::ObsBuffers& obs, std::span<const uint8_t> starting, std::span<float> probs)>;

struct EvalResult {
  std::string policy;
  std::vector<std::string> names;             // the env's episode metrics
  std::vector<std::vector<double>> episodes;  // per episode (environment e's k-th episode at k * envs + e)
  double mean(size_t metric) const;
  double std(size_t metric) const;
};

// `episodes` episodes from reset(seed): every policy evaluated with the same
// seed sees the same episodes (episode k of environment e starts from
// engine::episode_seed(seed, e, k)).
EvalResult evaluate(MultiEnv& env, uint64_t seed, int episodes, const std::string& name, const PolicyFn& policy);

// Uniform over each agent's allowed actions, one-hot.
PolicyFn random_policy(const MultiEnvShapes& shapes, uint64_t seed);

}  // namespace wire::learning
