// Where the lane graph's nodes and edges lie, bucketed in a uniform grid, so
// that what lies near a responder or its way is found without walking the
// whole graph (the 3,200-shelf hall's lanes have tens of thousands).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/base/geometry.hpp"
#include "engine/base/ids.hpp"
#include "engine/layout/op_graph.hpp"

namespace wire::engine {

class LaneIndex {
 public:
  LaneIndex() = default;
  explicit LaneIndex(const OperationGraph& g, double cell = 2.0);

  // Every node within the box [lo - reach, hi + reach] and every edge whose
  // path's bounding box meets it (a superset of what is within reach of
  // anything in [lo, hi]), each once, in increasing id order. Const and
  // shared by every episode of a model (threads included).
  void query(Vec2 lo, Vec2 hi, double reach, std::vector<NodeId>& nodes, std::vector<EdgeId>& edges) const;

 private:
  int cell_x(double x) const;
  int cell_y(double y) const;
  double cell_ = 2.0;
  Vec2 origin_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<NodeId>> node_cells_;
  std::vector<std::vector<EdgeId>> edge_cells_;
};

}  // namespace wire::engine
