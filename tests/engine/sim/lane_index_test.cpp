// The lane index finds every node and edge near a point: against the whole
// graph walked, on random points over a random graph.
#include "engine/sim/lane_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/base/rng.hpp"

namespace wire::engine {
namespace {

TEST(LaneIndex, FindsWhatWalkingTheGraphFinds) {
  Rng rng(3);
  OperationGraph g;
  for (int i = 0; i < 300; ++i) {
    g.nodes.push_back(OpNode{});
    g.nodes.back().pos = {rng.uniform(0, 40), rng.uniform(0, 25)};
  }
  for (int i = 0; i < 400; ++i) {
    OpEdge e;
    e.a = NodeId(rng.uniform_int(0, 299));
    e.b = NodeId(rng.uniform_int(0, 299));
    const Vec2 a = g.nodes[e.a].pos, b = g.nodes[e.b].pos;
    e.path = {a, 0.5 * (a + b) + Vec2{rng.uniform(-2, 2), rng.uniform(-2, 2)}, b};  // a bend
    g.edges.push_back(e);
  }
  const LaneIndex index(g, 2.0);
  std::vector<NodeId> nodes;
  std::vector<EdgeId> edges;
  long found = 0;
  for (int q = 0; q < 200; ++q) {
    const Vec2 p{rng.uniform(-3, 43), rng.uniform(-3, 28)};  // some off the graph's extent
    const double reach = rng.uniform(0.1, 4.0);
    index.query(p, p, reach, nodes, edges);
    EXPECT_TRUE(std::is_sorted(nodes.begin(), nodes.end()));
    EXPECT_TRUE(std::adjacent_find(edges.begin(), edges.end()) == edges.end());  // each once
    for (size_t n = 0; n < g.nodes.size(); ++n)
      if (distance(g.nodes[n].pos, p) < reach) {
        EXPECT_TRUE(std::binary_search(nodes.begin(), nodes.end(), NodeId(n))) << "node " << n << " query " << q;
        ++found;
      }
    for (size_t e = 0; e < g.edges.size(); ++e) {
      const auto& path = g.edges[e].path;
      bool near = false;
      for (size_t k = 1; k < path.size(); ++k) near = near || point_segment_distance(p, path[k - 1], path[k]) < reach;
      if (near) EXPECT_TRUE(std::binary_search(edges.begin(), edges.end(), EdgeId(e))) << "edge " << e << " query " << q;
    }
    EXPECT_LT(nodes.size(), g.nodes.size() / 2);  // and not the whole graph
  }
  EXPECT_GT(found, 50);
}

}  // namespace
}  // namespace wire::engine
