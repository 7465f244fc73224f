// A training run's hyperparameters: defaults here, overridden by a strict
// YAML file (`wire train --config F`, every key in docs/train.md; an unknown
// key or a value out of range is a located error).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "learning/constraint_model.hpp"

namespace wire::learning {

enum class Algo { maddpg, safe_maddpg };
const char* algo_name(Algo a);

struct TrainConfig {
  // Defaults of openai/maddpg (Lowe et al. 2017) for the MPE tasks.
  double lr_actor = 1e-2;
  double lr_critic = 1e-2;
  double gamma = 0.95;
  double tau = 0.01;              // soft target update: target += tau (online - target)
  int batch = 1024;
  int hidden = 64;                // units of each of the two hidden layers
  int64_t replay_capacity = 1'000'000;
  int64_t warmup = 25'600;        // transitions stored before the first update
  int update_every = 100;         // transitions (over all environments) per update
  double grad_clip = 0.5;         // norm of each parameter tensor's gradient (openai/maddpg's clip_by_norm)
  double logit_reg = 1e-3;        // actor penalty on the mean squared logit
  double temperature = 1.0;       // Gumbel-softmax
  bool action_features = false;   // critics also see the features of each agent's chosen move (see train.md)
  double explore_epsilon = 0;     // share of exploring actions drawn uniformly among the allowed ones
  double shaping = 0;             // weight of the env's potential-based shaping term (0: the env's reward as it is)
  bool share_parameters = false;  // one actor and one critic for all agents, agent id one-hot
  int checkpoint_every = 1000;    // episodes between `last` checkpoints
  int eval_window = 1000;         // episodes in the running mean that picks `best`
  // Safe-MADDPG (Sheebaelhamd et al. 2021; its code's values where it has them).
  std::vector<double> cost_limits;   // C_k per cost kind (empty: 0 for every kind)
  double safety_rho = 1000;          // the slack's L1 weight; 0: hard constraints, no slack
  int64_t cost_pretrain_steps = 50'000;  // random-action transitions the cost models learn from
  int cost_pretrain_epochs = 10;
  double cost_lr = 1e-3;
};

// The YAML text of a config, every key (written into a run directory).
std::string to_yaml(const TrainConfig& c);
// Throws engine::InputError (file:line:col, key) for a bad file.
TrainConfig parse_train_config(const std::string& text, const std::string& file);
TrainConfig load_train_config(const std::string& path);

// `wire constraints train --config F`: the model's sizes and switches
// (ConstraintConfig's keys), the steps K a sample spans and the batch.
struct ConstraintTrainConfig {
  ConstraintConfig model;
  int steps = 4;
  int batch = 32;
};
ConstraintTrainConfig parse_constraint_config(const std::string& text, const std::string& file);
ConstraintTrainConfig load_constraint_config(const std::string& path);

}  // namespace wire::learning
