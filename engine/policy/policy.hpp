// Heuristic responder policies: honest baselines and sanity checks for the
// learners. `idle` never responds; `greedy` sends each responder to the nearest
// unhandled incident by G' path length; `assign` solves the assignment of
// responders to open incidents by travel time (Hungarian), re-planned when an
// incident appears or ends.
#pragma once

#include <string>
#include <vector>

#include "engine/sim/simulation.hpp"

namespace wire::engine {

enum class PolicyKind { idle, greedy, assign };
PolicyKind parse_policy(const std::string& name);  // throws std::invalid_argument
const char* to_string(PolicyKind k);

class HeuristicPolicy {
 public:
  explicit HeuristicPolicy(PolicyKind kind) : kind_(kind) {}
  void reset();
  std::vector<ResponderAction> act(const Simulation& sim);

 private:
  void choose_targets(const Simulation& sim, const std::vector<IncidentId>& open);
  ResponderAction pursue(const Simulation& sim, ResponderId r, IncidentId target) const;

  PolicyKind kind_;
  std::vector<IncidentId> target_;      // per responder
  std::vector<IncidentId> last_open_;
};

// Toward `goal` over nodes responders can reach: a move action, or stay when there.
ResponderAction move_toward(const SimContext& c, const SimState& st, ResponderId r, NodeId goal);

// The responder-reachable node nearest a floor point.
NodeId responder_node_near(const SimContext& c, Vec2 p);
// The same among the nodes a responder may enter now (no cargo, no fire).
NodeId responder_node_near(const SimContext& c, const SimState* st, Vec2 p);

}  // namespace wire::engine
