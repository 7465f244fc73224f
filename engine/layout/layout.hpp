// The layout derived from a scenario's geometry: solids, occupancy raster, the
// physical space graph G (Def. 1) and the operation graph G' (Def. 2).
#pragma once

#include <string>
#include <vector>

#include "engine/scenario/footprint.hpp"
#include "engine/layout/lanes.hpp"
#include "engine/layout/op_graph.hpp"
#include "engine/layout/raster.hpp"
#include "engine/scenario/scenario.hpp"

namespace wire::engine {

// G: the key areas (shelves, stations) and the distances between neighbouring ones.
struct PhysNode {
  enum class Kind { shelf, station } kind = Kind::shelf;
  int index = 0;           // into Scenario::shelves or ::stations
  Vec2 pos;
  double w = 0;            // goods stored here
  NodeId op_node = kNoNode;
};

struct PhysEdge {
  int a = 0, b = 0;
  double d = 0;  // m: travel distance, face to face along G'
};

struct PhysicalGraph {
  std::vector<PhysNode> nodes;  // shelves in scenario order, then stations
  std::vector<PhysEdge> edges;
};

struct Layout {
  std::vector<Solid> solids;      // shelves, then obstacles
  OccupancyRaster raster;
  double agv_half_width = 0;
  std::vector<uint8_t> agv_free;  // cells an AGV centre may occupy, in G's connected floor
  std::vector<uint8_t> responder_free;  // the same for responders, from the depot's floor
  OperationGraph gp;
  LaneGraph lanes;                // what the AGVs drive (lanes.hpp)
  PhysicalGraph g;
  IdVec<NodeId, uint8_t> responder_reachable;  // per G' node
  std::vector<InputWarning> warnings;          // legal but self-defeating (shelves responders cannot reach)
};

// Derives the layout; throws InputError when a station or shelf cannot be
// reached, or responders cannot get anywhere.
Layout derive_layout(const Scenario& s);

// The operation graph on its own (used by derive_layout).
OperationGraph build_operation_graph(const Scenario& s, const std::vector<Solid>& solids, const OccupancyRaster& r,
                                     std::vector<uint8_t>& main_free);

PhysicalGraph build_physical_graph(const Scenario& s, const OperationGraph& gp);

}  // namespace wire::engine
