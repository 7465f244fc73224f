// The multi-agent environment: the paper's CMDP (S, U, R, C) over one
// Simulation. The one interface learners use. No LibTorch here: observations,
// states, masks, rewards and costs are written into caller-owned contiguous
// float buffers, so a learner can wrap them as tensors without copying.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"
#include "engine/sim/simulation.hpp"

namespace wire::engine {

// Observation layout (docs/env.md). Defaults suit the shipped layouts.
struct EnvConfig {
  int grid = 11;             // n: cells per side of the local grid, centred on the responder
  double cell = 1.0;         // m per grid cell
  int max_moves = 6;         // move actions: toward up to this many G' neighbours
  int max_incidents = 6;     // open incidents described in the vector part, nearest first
  double unsafe_budget = 0.05;  // h_c: share of an episode's decisions allowed to be unsafe
};

// Grid channels, in order.
enum GridChannel : int {
  kChSolid = 0,       // shelves, obstacles, outside the floor
  kChAgvMoving,       // AGV footprints, moving or about to
  kChAgvStopped,      // AGV footprints stopped by an incident
  kChResponder,       // other responders
  kChCargo,           // fallen cargo on free floor
  kChFire,            // fire: burning cells' heat release share, and hot cells
  kChIncidentA,       // device failure markers
  kChIncidentB,       // shelf anomaly markers
  kChIncidentC,       // fire incident markers
  kChNode,            // G' nodes (responder-reachable)
  kGridChannels
};
const char* channel_name(int ch);

// Constraint types of the cost vector (eqs. 3.2, 3.3, resources).
enum CostKind : int { kCostSafeDistance = 0, kCostTime, kCostResource, kCostKinds };

// Discrete actions: 0 stay, 1..max_moves move toward the k-th neighbour (in
// the order of ActionOptions::moves), then respond, pickup, drop.
struct ActionLayout {
  int stay = 0, move0 = 1, respond = 0, pickup = 0, drop = 0, count = 0;
};

struct StepInfo {
  double time = 0;
  double team_reward = 0;
  int incidents_open = 0;
  bool done = false;
  bool blew_up = false;
};

// One G' node's features in the snapshot, in this order.
inline constexpr int kNodeFeatures = 7;  // w, f(t), fire intensity, blocked, open incident, incident type, AGVs present

class Env {
 public:
  Env(const Scenario& s, const Layout& L, const EnvConfig& cfg = {});

  int n_agents() const { return n_agents_; }
  const EnvConfig& config() const { return cfg_; }
  const ActionLayout& actions() const { return act_; }
  int n_actions() const { return act_.count; }
  size_t grid_size() const { return static_cast<size_t>(cfg_.grid) * cfg_.grid * kGridChannels; }
  size_t vector_size() const { return vector_size_; }
  size_t obs_size() const { return grid_size() + vector_size_; }   // per agent: grid, then vector
  size_t state_size() const { return state_size_; }
  size_t node_count() const { return L_.gp.nodes.size(); }

  // Buffers, all caller-owned and contiguous, agent-major:
  //   obs   n_agents x obs_size      masks n_agents x n_actions (1 = allowed)
  //   rewards n_agents               costs n_agents x kCostKinds
  //   dones n_agents
  void reset(uint64_t seed, float* obs, uint8_t* masks);
  StepInfo step(const int32_t* actions, float* obs, uint8_t* masks, float* rewards, float* costs, uint8_t* dones);
  // The relaxed form: per agent a probability (or score) per action; the
  // allowed action with the largest one is taken.
  StepInfo step_relaxed(const float* probs, float* obs, uint8_t* masks, float* rewards, float* costs, uint8_t* dones);

  // S = {M_c, h_c, I_t, A_t} flattened: every agent's vector part, then
  // episode features (time, operation and incident status).
  void state(float* out) const;
  // F_X: every agent's local grid, stacked (n_agents x grid_size()).
  void stacked_grids(float* out) const;
  // The G' snapshot: node features (node_count x kNodeFeatures); adjacency is
  // constant: layout().gp.
  void graph_snapshot(float* node_features) const;
  // Ground-truth constraint matrix M_c (n_agents x grid x grid, 0/1): the
  // cells holding a constraint entity (a device or responder within d, a
  // burning cell, a blocked node, a stopped AGV whose deadline is at risk);
  // threshold h_c; the accumulated violation counts per agent and kind.
  void constraint_matrix(uint8_t* mc) const;
  double constraint_threshold() const;
  const std::vector<std::array<int, kCostKinds>>& violations() const { return violations_; }

  // The discrete action that carries out `a` for agent i now (stay if none does).
  int32_t action_index(int i, const ResponderAction& a) const;

  const Simulation& sim() const { return sim_; }
  const Layout& layout() const { return L_; }
  bool done() const { return sim_.done(); }

 private:
  void observe(float* obs, uint8_t* masks);
  void observe_agent(int i, float* obs, uint8_t* mask) const;
  void compute_costs(float* costs);
  void stamp(float* grid, Vec2 centre, Vec2 p, double radius, int ch, float value) const;

  const Scenario& s_;
  const Layout& L_;
  EnvConfig cfg_;
  Simulation sim_;
  int n_agents_;
  ActionLayout act_;
  size_t vector_size_ = 0, state_size_ = 0;
  std::vector<ResponderAction> actions_;
  std::vector<ActionOptions> options_;
  std::vector<std::array<int, kCostKinds>> violations_;
  // Scratch, reused every step.
  mutable std::vector<double> node_dist_;
  mutable std::vector<int32_t> incident_order_;
  std::vector<int> exhaust_before_;
  std::vector<double> tank_before_;
  std::vector<int32_t> relaxed_;
};

}  // namespace wire::engine
