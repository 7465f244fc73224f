// G' = (V', E'), the operation graph (paper Def. 2): the motion areas of the
// devices, derived from the free floor, with the loss slot f(t) of each node.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/base/fn_ref.hpp"
#include "engine/base/geometry.hpp"
#include "engine/base/ids.hpp"

namespace wire::engine {


// What a node is for; a node may be several at once (an access point at an
// aisle intersection).
enum NodeRole : uint8_t {
  kJunction = 1,  // corridors meet
  kDeadEnd = 2,   // a corridor ends
  kAccess = 4,    // in front of one or more shelf faces
  kStation = 8,   // at a station
  kWaypoint = 16  // splits a loop or a parallel corridor so G' stays simple
};

// A face of a shelf that an AGV can reach, and from where.
struct ShelfAccess {
  int shelf = 0;
  Face face = Face::pos_x; // in the shelf's own frame
  NodeId node = kNoNode;
  double approach = 0;     // m from the face to the node
};

struct OpNode {
  Vec2 pos;
  uint8_t roles = 0;
  std::string zone;          // id: the motion area it belongs to (rack, shelf or station id; "aisle")
  int station = -1;          // index into Scenario::stations when kStation
  std::vector<int> shelves;  // shelves reachable from here
  double w = 0;              // goods stored at the shelves whose primary access this is
  double f = 0;              // f(t): loss value so far (the engine fills it in)
};

struct OpEdge {
  NodeId a = kNoNode, b = kNoNode;
  double length = 0;         // m along `path`
  std::vector<Vec2> path;    // from a to b, through free floor
};

// Memory a search reuses: the caller's (one per simulation or thread), so
// searches that run every step allocate nothing once warm.
struct SearchScratch {
  std::vector<std::pair<double, NodeId>> heap;
  IdVec<NodeId, double> dist;
  IdVec<NodeId, NodeId> prev;
  std::vector<NodeId> touched;  // where a path search wrote dist and prev (the next one undoes only those)
};

// Path lengths from a node, per node (infinity when unreachable).
using NodeDistances = IdVec<NodeId, double>;

class OperationGraph {
 public:
  IdVec<NodeId, OpNode> nodes;
  IdVec<EdgeId, OpEdge> edges;
  std::vector<ShelfAccess> access;      // every reachable face
  std::vector<NodeId> shelf_node;       // primary access node per shelf
  std::vector<NodeId> station_node;     // node per station

  // Call after nodes and edges are final.
  void build_adjacency();
  // (neighbour, edge) pairs of n.
  struct Link {
    NodeId node;
    EdgeId edge;
  };
  const Link* links_begin(NodeId n) const { return links_.data() + offsets_[n.index()]; }
  const Link* links_end(NodeId n) const { return links_.data() + offsets_[n.index() + 1]; }
  int degree(NodeId n) const { return offsets_[n.index() + 1] - offsets_[n.index()]; }

  // Which nodes and edges a search may use (empty: all).
  using NodeFilter = FnRef<bool(NodeId)>;
  using EdgeFilter = FnRef<bool(EdgeId)>;
  // Shortest path lengths from `from` to every node (infinity when unreachable).
  NodeDistances distances_from(NodeId from, NodeFilter node_ok = nullptr) const;
  void distances_from(NodeId from, NodeDistances& out, SearchScratch& scratch, NodeFilter node_ok = nullptr) const;
  // Node sequence of a shortest path, empty when there is none. Ties are
  // broken by node id, so paths never depend on heap order.
  std::vector<NodeId> shortest_path(NodeId from, NodeId to, NodeFilter node_ok = nullptr,
                                    EdgeFilter edge_ok = nullptr) const;
  void shortest_path(NodeId from, NodeId to, std::vector<NodeId>& out, SearchScratch& scratch,
                     NodeFilter node_ok = nullptr, EdgeFilter edge_ok = nullptr) const;
  // The same searches with a filter on each step (from a node, over one of
  // its links), for graphs that are not driven both ways everywhere: a path
  // from `from` to `to`, and distances from `from` to every node.
  using StepFilter = FnRef<bool(NodeId from, const Link& step)>;
  void shortest_path_by(NodeId from, NodeId to, std::vector<NodeId>& out, SearchScratch& scratch, StepFilter step_ok) const;
  // `settled` (none: never) is told each node whose distance is final, in
  // order of distance; true ends the search, leaving farther nodes at a
  // tentative distance or infinity, never below the last one settled.
  using Settled = FnRef<bool(NodeId, double)>;
  void distances_by(NodeId from, NodeDistances& out, SearchScratch& scratch, StepFilter step_ok,
                    Settled settled = nullptr) const;
  // Number of connected components.
  int components() const;

 private:
  std::vector<int32_t> offsets_;
  std::vector<Link> links_;
};

}  // namespace wire::engine
