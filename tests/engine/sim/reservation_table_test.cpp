// The reservation table's one-look-up answers against the rule walked out
// over the conflict lists, on a random lane-like graph with random holds,
// holds written over and resets (the planner's results depend on it exactly).
#include "engine/sim/reservation_table.hpp"

#include <gtest/gtest.h>

#include <random>

namespace wire::engine {
namespace {

OperationGraph grid_graph(int w, int h, double spacing) {
  OperationGraph g;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      g.nodes.push_back(OpNode{});
      g.nodes.back().pos = {x * spacing, y * spacing};
    }
  const auto link = [&](int a, int b) {
    OpEdge e;
    e.a = NodeId(a);
    e.b = NodeId(b);
    e.path = {g.nodes[e.a].pos, g.nodes[e.b].pos};
    e.length = distance(e.path[0], e.path[1]);
    g.edges.push_back(e);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x + 1 < w) link(y * w + x, y * w + x + 1);
      if (y + 1 < h) link(y * w + x, (y + 1) * w + x);
    }
  g.build_adjacency();
  return g;
}

// The rule as the AGVs' execution applies it (operations.cpp:
// node_available, edge_available), walked out over the conflict lists.
struct Plain {
  const ReservationConflicts& rc;
  size_t nn, ne;
  std::vector<int32_t> node, edge;
  bool ok(int32_t h, int32_t who) const { return h == 0 || h == who; }
  // Standing on n: nobody else on it or touching it, nor driving near it.
  bool node_free(size_t t, NodeId n, int32_t who) const {
    if (!ok(node[t * nn + n.index()], who)) return false;
    for (NodeId x : rc.node_conflicts[n])
      if (!ok(node[t * nn + x.index()], who)) return false;
    for (EdgeId f : rc.node_near_edges[n])
      if (!ok(edge[t * ne + f.index()], who)) return false;
    return true;
  }
  // Driving e: both ends free to stand on, nobody else standing near it,
  // nor driving it or an edge too close to it.
  bool edge_free(const OperationGraph& g, size_t t, EdgeId e, int32_t who) const {
    if (!node_free(t, g.edges[e].a, who) || !node_free(t, g.edges[e].b, who)) return false;
    for (NodeId x : rc.edge_near_nodes[e])
      if (!ok(node[t * nn + x.index()], who)) return false;
    if (!ok(edge[t * ne + e.index()], who)) return false;
    for (EdgeId f : rc.edge_conflicts[e])
      if (!ok(edge[t * ne + f.index()], who)) return false;
    return true;
  }
};

TEST(ReservationTable, AnswersAsTheConflictListsSayThroughOverwritesAndResets) {
  // Nodes 0.8 m apart with a 1.2 m clearance: neighbours and diagonals touch,
  // edges come near nodes beside them.
  const OperationGraph g = grid_graph(6, 5, 0.8);
  const ReservationConflicts rc = reservation_conflicts(g, 1.2);
  const size_t nn = g.nodes.size(), ne = g.edges.size(), steps = 5;
  ASSERT_GT(rc.edge_near_nodes[EdgeId(0)].size() + rc.node_conflicts[NodeId(0)].size(), 0u);
  ReservationTable table;
  Plain plain{rc, nn, ne, {}, {}};
  std::mt19937 rng(7);
  int checked_busy = 0;
  for (int round = 0; round < 30; ++round) {
    table.reset(rc, steps);
    plain.node.assign(nn * steps, 0);
    plain.edge.assign(ne * steps, 0);
    const int holds = static_cast<int>(rng() % 40);
    for (int k = 0; k < holds; ++k) {
      const size_t t = rng() % steps;
      const int32_t who = 1 + static_cast<int32_t>(rng() % 4);  // few agents: overwrites happen
      if (rng() % 3 == 0) {
        const EdgeId e(static_cast<int32_t>(rng() % ne));
        table.hold_edge(t, e, who);
        plain.edge[t * ne + e.index()] = who;
      } else {
        const NodeId n(static_cast<int32_t>(rng() % nn));
        table.hold_node(t, n, who);
        plain.node[t * nn + n.index()] = who;
      }
    }
    for (size_t t = 0; t < steps; ++t)
      for (int32_t who = 1; who <= 5; ++who) {
        for (size_t n = 0; n < nn; ++n) {
          const bool want = plain.node_free(t, NodeId(n), who);
          ASSERT_EQ(table.node_free(t, NodeId(n), who), want) << "round " << round << " step " << t << " node " << n;
          checked_busy += !want;
        }
        for (size_t e = 0; e < ne; ++e)
          ASSERT_EQ(table.edge_free(t, EdgeId(e), who), plain.edge_free(g, t, EdgeId(e), who))
              << "round " << round << " step " << t << " edge " << e;
      }
  }
  EXPECT_GT(checked_busy, 1000);  // the holds did block something
}

}  // namespace
}  // namespace wire::engine
