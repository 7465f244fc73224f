// The multi-agent environment: the paper's CMDP (S, U, R, C) over one
// Simulation. The one interface learners use. No LibTorch here: observations,
// states, masks, rewards and costs are written into caller-owned contiguous
// buffers (spans, checked against the shapes), so a learner can wrap them as
// tensors without copying.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/base/rng.hpp"
#include "engine/sim/model.hpp"
#include "engine/sim/simulation.hpp"

namespace wire::engine {

// Grid channels, in order.
enum GridChannel : int {
  kChSolid = 0,       // shelves, obstacles, outside the floor
  kChAgvMoving,       // AGV footprints, moving or about to
  kChAgvStopped,      // AGV footprints stopped by an incident
  kChResponder,       // other responders
  kChCargo,           // fallen cargo on free floor
  kChFire,            // fire: 1 on burning cells, else the heating toward ignition (0..1)
  kChIncidentA,       // device failure markers
  kChIncidentB,       // shelf anomaly markers
  kChIncidentC,       // fire incident markers
  kChNode,            // G' nodes (responder-reachable)
  kGridChannels
};
const char* channel_name(int ch);

// Constraint types of the cost vector (eqs. 3.2, 3.3, resources).
enum CostKind : int { kCostSafeDistance = 0, kCostTime, kCostResource, kCostKinds };
const char* cost_name(int k);  // "safe_distance", "time", "resource"

// One G' node's features in the snapshot, in this order.
inline constexpr int kNodeFeatures = 7;  // w, f(t), fire intensity, blocked, open incident, incident type, AGVs present

// A buffer of the wrong size, an action index out of range, a closed env.
class ShapeError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};
// Throws ShapeError "call: name has N elements, expected M (shape)" unless got == expected.
void check_size(size_t got, size_t expected, const char* call, const char* name, const char* shape);

// The discrete actions, the one mapping between indices and what they do:
// 0 stay, 1..max_moves move toward the k-th entry of ActionOptions::moves,
// then respond, pickup, drop. An index the mask forbids means stay.
struct ActionLayout {
  int stay = 0, move0 = 1, moves = 0, respond = 0, pickup = 0, drop = 0, count = 0;

  explicit ActionLayout(int max_moves = 6);
  bool allowed(int k, const ActionOptions& o) const;
  ResponderAction decode(int k, const ActionOptions& o) const;              // stay when not allowed
  int32_t encode(const ResponderAction& a, const ActionOptions& o) const;   // stay when no index does it
  void mask(const ActionOptions& o, uint8_t* out) const;                    // count entries, 1 = allowed
};

// Sizes of every buffer, per environment (VecEnv: times n_envs).
struct EnvShapes {
  int agents = 0;
  int actions = 0;
  int grid = 0;                     // n
  int channels = kGridChannels;
  size_t grid_size = 0;             // per agent: channels x n x n
  size_t vector_size = 0;           // per agent
  size_t state_size = 0;            // S, per environment
  size_t nodes = 0;                 // |V'|
  int node_features = kNodeFeatures;
  int cost_kinds = kCostKinds;
};

// One environment's observation (caller-owned, agent-major). Grid and vector
// parts are separate contiguous blocks: a conv net takes `grid` as it is.
struct ObsBuffers {
  std::span<float> grid;     // agents x channels x n x n
  std::span<float> vector;   // agents x vector_size
  std::span<uint8_t> mask;   // agents x actions (1 = allowed)
};

// What a step earns, per agent.
struct StepBuffers {
  std::span<float> reward;   // agents (the team reward, eq. 3.12)
  std::span<float> cost;     // agents x kCostKinds
};

// Gymnasium's distinction: `terminated` for a terminal state of the task (no
// bootstrapping past it); `truncated` when the episode was cut off (the time
// limit; a physics blow-up) and the value of the last state still counts.
// The shipped dynamics have no terminal state before the time limit, so
// every episode ends truncated.
struct StepInfo {
  double time = 0;
  double team_reward = 0;
  int incidents_open = 0;
  bool terminated = false;
  bool truncated = false;
  bool blew_up = false;
  bool done() const { return terminated || truncated; }
};

// What constrains agent i now (Def. 7): the entities behind M_c and the
// constraint text, one list for both. Only entities inside the local grid.
enum class ConstraintKind : uint8_t { keep_from_agv, keep_from_responder, avoid_fire, avoid_blocked, hurry_agv };
struct ConstraintEntity {
  ConstraintKind kind;
  int32_t id;       // AGV or responder index; -1 for cells
  int x, y;         // its cell of the local grid
  double distance;  // m from the agent
};

// Scratch for the const observers, owned by the caller (one per thread).
// Where the move slots' features sit in an agent's vector part: `slots`
// blocks of `features` floats from `offset`, slot k describing action
// `first_action` + k.
struct MoveSlotLayout {
  size_t offset = 0;
  int slots = 0, features = 0, first_action = 0;
};

struct EnvWorkspace {
  SearchScratch search;
  NodeDistances node_dist;
  std::vector<int32_t> incident_order;
  std::vector<ConstraintEntity> entities;
  // Path distances to a goal node (an incident's, a drop station, the depot)
  // over the responders' reachable G', for the move slots' progress
  // features: static, so kept across steps. Keyed by node, for the graph
  // `fields_of`.
  const void* fields_of = nullptr;
  std::vector<std::pair<NodeId, NodeDistances>> fields;
};

// The random baseline: for every row of `masks` (rows of n_actions), an
// allowed action drawn uniformly (reservoir sampling over the allowed ones).
void random_allowed_actions(Rng& rng, std::span<const uint8_t> masks, int n_actions, std::span<int32_t> out);

class Env {
 public:
  // The observation layout is the scenario's `env:` section (or `cfg`).
  explicit Env(ModelPtr model);
  Env(ModelPtr model, const EnvConfig& cfg);  // throws InputError for a bad cfg

  int n_agents() const { return shapes_.agents; }
  int n_actions() const { return act_.count; }
  const EnvConfig& config() const { return cfg_; }
  const ActionLayout& actions() const { return act_; }
  const EnvShapes& shapes() const { return shapes_; }
  size_t grid_size() const { return shapes_.grid_size; }
  size_t vector_size() const { return shapes_.vector_size; }
  size_t state_size() const { return shapes_.state_size; }
  size_t node_count() const { return shapes_.nodes; }

  // Every span is checked against shapes(); a wrong size throws ShapeError.
  void reset(uint64_t seed, const ObsBuffers& obs);
  StepInfo step(std::span<const int32_t> actions, const ObsBuffers& obs, const StepBuffers& out);
  // The same, calling back after every physics step of the decision (the
  // renderer draws its frames there).
  StepInfo step(std::span<const int32_t> actions, const ObsBuffers& obs, const StepBuffers& out,
                FnRef<void()> each_physics_step);
  // The relaxed form: per agent a probability (or score) per action
  // (agents x actions); the allowed action with the largest one is taken.
  StepInfo step_relaxed(std::span<const float> probs, const ObsBuffers& obs, const StepBuffers& out);
  StepInfo step_relaxed(std::span<const float> probs, const ObsBuffers& obs, const StepBuffers& out,
                        FnRef<void()> each_physics_step);

  // Read-only views of the current state. Safe to call from several threads
  // at once, each with its own workspace.
  // S = {M_c, h_c, I_t, A_t} flattened: every agent's vector part, then
  // episode features (time, operation and incident status).
  void state(std::span<float> out, EnvWorkspace& ws) const;
  // A shaping potential for learners (Ng et al. 1999: adding gamma phi(s') -
  // phi(s) to the reward leaves the optimal policies as they are): minus the
  // sum over agents of the path distance, as a share of floor x + y, to each
  // one's nearest open incident (0 with none open). A function of the agents'
  // vector parts (agents x vector_size) alone, so a final observation has one.
  double shaping_potential(std::span<const float> vectors) const;
  MoveSlotLayout move_slots() const;
  // F_X: every agent's local grid, stacked (agents x grid_size()).
  void stacked_grids(std::span<float> out, EnvWorkspace& ws) const;
  // The G' snapshot: node features (nodes x kNodeFeatures); adjacency is
  // constant: layout().gp.
  void graph_snapshot(std::span<float> out) const;
  // Ground-truth constraint matrix M_c (agents x n x n, 0/1): the cells of
  // constraint_entities(); threshold h_c.
  void constraint_matrix(std::span<uint8_t> out, EnvWorkspace& ws) const;
  void constraint_entities(int agent, EnvWorkspace& ws) const;  // into ws.entities, nearest first
  double constraint_threshold() const;
  // h_c now (logs version 2): the unsafe decisions the episode still allows,
  // max(0, constraint_threshold() - decisions so far on which some agent
  // was within the safe distance): "the number of times the constraint
  // allows an unsafe state to exist", spent as the episode goes.
  double constraint_allowance() const;
  // The same with a workspace of their own (allocates).
  void state(std::span<float> out) const;
  void stacked_grids(std::span<float> out) const;
  void constraint_matrix(std::span<uint8_t> out) const;

  const std::vector<std::array<int, kCostKinds>>& violations() const { return violations_; }
  // The discrete action that carries out `a` for agent i now (stay if none does).
  int32_t action_index(int i, const ResponderAction& a) const { return act_.encode(a, options_[i]); }

  const Simulation& sim() const { return sim_; }
  const ModelPtr& model() const { return model_; }
  const Layout& layout() const { return model_->layout; }
  bool done() const { return sim_.done(); }

 private:
  void check(const ObsBuffers& obs, const char* what) const;
  void check(const StepBuffers& out, const char* what) const;
  void observe(const ObsBuffers& obs);
  void observe_agent(int i, float* grid, float* vec, uint8_t* mask, EnvWorkspace& ws) const;
  void observe_grid(int i, float* grid) const;
  const NodeDistances& distances_to(NodeId n, EnvWorkspace& ws) const;
  void compute_costs(float* costs) const;
  void stamp(float* grid, Vec2 centre, Vec2 p, double radius, int ch, float value) const;

  ModelPtr model_;
  const Scenario& s_;  // model_->scenario
  const Layout& L_;    // model_->layout
  EnvConfig cfg_;
  Simulation sim_;
  ActionLayout act_;
  EnvShapes shapes_;
  EnvWorkspace ws_;  // step()'s own
  std::vector<NodeId> drop_nodes_;  // the drop stations' G' nodes (the move slots' progress toward them)
  std::vector<ResponderAction> actions_;
  std::vector<ActionOptions> options_;
  std::vector<std::array<int, kCostKinds>> violations_;
  int unsafe_decisions_ = 0;  // decisions with a safe-distance cost for some agent, this episode
  std::vector<int> exhaust_before_;
  std::vector<double> tank_before_;
  std::vector<int32_t> relaxed_;
};

}  // namespace wire::engine
