// The AGVs' lane graph (docs/operation-graph.md, "Lanes"): G' where a
// corridor fits one AGV, and two one-way lanes, one each way and each kept to
// the right, where it fits two side by side with their clearance. AGVs drive
// it; responders keep to G', the paper's graph (in the lane of their way
// where there are two: SimContext::keep_right).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/base/ids.hpp"
#include "engine/layout/op_graph.hpp"
#include "engine/layout/raster.hpp"
#include "engine/layout/sweep.hpp"
#include "engine/scenario/scenario.hpp"

namespace wire::engine {

// What two AGVs' footprints keep apart (the traffic's rule, reservation_table.hpp).
inline constexpr double kAgvMargin = 0.1;
// Centres of two AGVs closer than this may touch, whichever way they face:
// their footprints' diagonal and the margin.
double agv_clearance(const Scenario& s);
// What an AGV's footprint keeps from solids and the floor's edge on the lanes.
inline constexpr double kAgvSolidMargin = 0.01;

struct LaneGraph {
  // Every G' node under its own id (those inside two-lane corridors are left
  // without edges), then the lanes' nodes.
  OperationGraph g;
  std::vector<uint8_t> one_way;      // per edge: driven from a to b only
  std::vector<uint8_t> junction;     // per node: where three or more ways of G' meet
  IdVec<NodeId, NodeId> gp_node;     // per node: the G' node it stands for
  std::vector<NodeId> shelf_node;    // per shelf: where AGVs load and unload there
  std::vector<NodeId> station_node;  // per station
  int two_lane_corridors = 0, one_lane_corridors = 0;
  // Ways of G' an AGV's footprint does not fit (left out), and the worst place.
  int ways_too_narrow = 0;
  SweepHit narrowest;

  // Per G' node n: a node of the lane graph standing for it (n itself, or its
  // lane toward the corridor's higher end when n is inside a two-lane one).
  IdVec<NodeId, NodeId> gp_lane;

  bool drivable(EdgeId e, NodeId from) const { return !one_way[e.index()] || g.edges[e].a == from; }
};

// A corridor gets two lanes only where an AGV's footprint (`agv`, an exact
// sweep) drives each lane and turns at each of its bends clear of solids.
LaneGraph build_lanes(const Scenario& s, const OperationGraph& gp, const OccupancyRaster& r,
                      const std::vector<uint8_t>& agv_free, const FootprintSweep& agv);

// Shortest driving distances to `to` from every node (one-way lanes
// respected; infinity where it cannot be reached).
NodeDistances distances_to(const LaneGraph& lanes, NodeId to);
void distances_to(const LaneGraph& lanes, NodeId to, NodeDistances& out, SearchScratch& scratch,
                  OperationGraph::Settled settled = nullptr);

// A shortest drive from `from` to `to` (both included) over what the filters
// accept; empty when there is none. Deterministic.
void drive_path(const LaneGraph& lanes, NodeId from, NodeId to, std::vector<NodeId>& out,
                OperationGraph::NodeFilter node_ok = nullptr, OperationGraph::EdgeFilter edge_ok = nullptr);
void drive_path(const LaneGraph& lanes, NodeId from, NodeId to, std::vector<NodeId>& out, SearchScratch& scratch,
                OperationGraph::NodeFilter node_ok = nullptr, OperationGraph::EdgeFilter edge_ok = nullptr);

}  // namespace wire::engine
