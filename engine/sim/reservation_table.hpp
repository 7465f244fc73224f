// The traffic planner's space-time reservations (docs/model.md, "Traffic"):
// who holds each lane node and edge at each step of the window, and the one
// rule of which places two AGVs may not hold at once.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/base/ids.hpp"
#include "engine/layout/op_graph.hpp"

namespace wire::engine {

// Which places two AGVs may not hold at once (one rule, shared with the
// reservations that keep bodies apart): places where their footprints could
// come closer than a margin. An AGV faces along the edge it drives, and on a
// node along one of the node's edges or turning in place between two of them
// (the least turn: a rectangle turned half round is itself), so its
// footprints there are those rectangles, not the circle of its diagonal.
struct ReservationConflicts {
  IdVec<NodeId, std::vector<NodeId>> node_conflicts;
  IdVec<EdgeId, std::vector<NodeId>> edge_near_nodes;
  IdVec<NodeId, std::vector<EdgeId>> node_near_edges;  // the inverse of edge_near_nodes
  // Edges two AGVs may not drive at once: somewhere closer than the
  // clearance, other than where both are that close to an end they share
  // (that end's node keeps them apart there).
  IdVec<EdgeId, std::vector<EdgeId>> edge_conflicts;
  // The rule the AGVs' execution applies (operations.cpp: node_available,
  // edge_available), gathered per place. Standing on a node is kept off by
  // one standing on it or touching it and by one driving an edge near it;
  // driving an edge, by what keeps one off both its ends, one standing near
  // it, and one driving it or an edge too close to it.
  IdVec<EdgeId, std::vector<NodeId>> edge_blockers;        // nodes whose holder keeps others off the edge
  IdVec<NodeId, std::vector<EdgeId>> node_blocks;          // the inverse
  IdVec<EdgeId, std::vector<EdgeId>> edge_blocking_edges;  // edges whose driver keeps others off the edge
  IdVec<EdgeId, std::vector<EdgeId>> edge_blocks;          // the inverse
};
// For AGVs of footprint `size` (m), kept `margin` (m) apart.
ReservationConflicts reservation_conflicts(const OperationGraph& g, Vec2 size, double margin);
// For round AGVs: centres closer than `clearance` conflict.
ReservationConflicts reservation_conflicts(const OperationGraph& g, double clearance);

// Holders per (step, node) and (step, edge), plus, per place and step, a
// summary of every holder that keeps others off it, so that "may agent v
// take this node (or drive this edge) at step t" is one look-up rather than
// a walk over the conflict lists at every A* expansion. A holder written
// over is undone exactly: the summary of that place is counted again.
class ReservationTable {
 public:
  // Everything free, for `steps` steps (0..steps-1) of `rc`'s graph.
  void reset(const ReservationConflicts& rc, size_t steps);
  // `who` (agent + 1, never 0) stands on (or is bound for) node n, or drives
  // edge e, at step t.
  void hold_node(size_t t, NodeId n, int32_t who);
  void hold_edge(size_t t, EdgeId e, int32_t who);
  // No one but `who` stands on or touches node n, or drives near it, at step t.
  bool node_free(size_t t, NodeId n, int32_t who) const { return node_sum_[at(n, t)].free_for(who); }
  // No one but `who` keeps an AGV off edge e at step t (the rule above).
  bool edge_free(size_t t, EdgeId e, int32_t who) const { return edge_sum_[at(e, t)].free_for(who); }

 private:
  // The holders of a place's sources: how many are held, one of them, and
  // how many by that one. Free for v when none is held or all are by v.
  struct Summary {
    int32_t holder = 0;
    uint16_t held = 0, by_holder = 0;
    bool free_for(int32_t v) const { return held == 0 || (held == by_holder && holder == v); }
    void add(int32_t v);
  };
  // Place-major: a search asks about one place over consecutive steps.
  template <class Place>
  size_t at(Place p, size_t t) const {
    return p.index() * steps_ + t;
  }
  void recount_node(size_t t, NodeId n);
  void recount_edge(size_t t, EdgeId e);

  const ReservationConflicts* rc_ = nullptr;
  size_t nn_ = 0, ne_ = 0, steps_ = 0;
  std::vector<int32_t> node_, edge_;        // holders, 0 free
  std::vector<Summary> node_sum_, edge_sum_;
  std::vector<uint32_t> held_nodes_, held_edges_;  // cells of node_ / edge_ held since the reset
};

}  // namespace wire::engine
