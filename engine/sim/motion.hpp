// Driving along G': positions on edges and route planning, shared by AGVs and
// responders.
#pragma once

#include <vector>

#include "engine/physics/physics_world.hpp"
#include "engine/sim/sim_context.hpp"
#include "engine/sim/sim_state.hpp"

namespace wire::engine {

Vec2 place_position(const SimContext& c, const GraphPlace& p, double* heading = nullptr);

// The node a place counts as being at: its node, or the nearer end of its edge.
NodeId nearest_node(const SimContext& c, const GraphPlace& p);

// The same for an AGV on the lane graph.
Vec2 lane_position(const SimContext& c, const GraphPlace& p, double* heading = nullptr);
// The G' node an AGV counts as being at.
NodeId agv_gp_node(const SimContext& c, const Agv& a);

// Shortest node sequence from `from` to `to` (both included) over nodes and
// edges the filters accept; empty when there is none. Deterministic.
std::vector<NodeId> plan_route(const SimContext& c, NodeId from, NodeId to,
                               OperationGraph::NodeFilter node_ok = nullptr,
                               OperationGraph::EdgeFilter edge_ok = nullptr);

// Distances from `from` to every node under the same filters.
NodeDistances route_distances(const SimContext& c, NodeId from, OperationGraph::NodeFilter node_ok = nullptr);

// Speed after one step toward `target`, changing by at most accel * dt.
inline double approach(double speed, double target, double accel, double dt) {
  if (speed < target) return std::min(target, speed + accel * dt);
  return std::max(target, speed - accel * dt);
}

}  // namespace wire::engine
